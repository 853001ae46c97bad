"""What users run: case files, the command line, the two-step method, synthetic terrain.

:mod:`.case` loads and runs a case file (:mod:`.schema` checks it,
:mod:`.case_ensemble` runs its ensemble and calibration tables), :mod:`.cli` is
the ``landlab-debris`` command, :mod:`.two_step` the two-step method with
:mod:`.loose_deposit`, and :mod:`.synthetic` builds valleys, landslides and
catchments.
"""
