"""Bodies of flow: the soil particles that settle together (docs/model.md Section 9).

A front that pauses while the flow behind it still pushes must not join the
bed: :func:`restart_stirred_clocks` links the debris particles into bodies
of flow and keeps the rest clocks of a body at zero while enough of it
moves, so that a body settles (:func:`.deposition.settle_and_remove`) only
once it has stopped as a whole.
"""

import numpy as np
from numba import njit

from .bundles import DEPTH, REST_TIME, SOIL, VOLUME, VX, VY, X, Y
from .integrate import LEFT, rest_speed_squared
from .terrain import node_of


@njit(cache=True)
def restart_stirred_clocks(data, state, n, raster, reach, const, moving_fraction, debris):
    """Restart the rest clock of every soil particle whose flow is not yet still.

    The particles of debris (soil concentration at least ``debris``; the
    component passes half of ``max_concentration``), linked where their
    nodes are at most
    ``reach`` nodes apart (in rows and in columns: within the pair forces'
    reach), make up separate bodies of flow. A body of which more than
    ``moving_fraction`` of the volume moves faster than its rest speed
    (``rest_froude sqrt(g h)``, each particle at its own depth) is stirred:
    the clock (``REST_TIME``) of each of its particles is set back to zero,
    so that none of them joins the bed while that much of the body moves.
    A front that pauses while the flow behind it still pushes stays in the
    flow, part of its pressure field, held by its own yield until the whole
    body has stopped (docs/model.md Section 9). Muddier water links nothing
    and stirs nothing (it runs past a deposit without pushing it): each of
    its particles joins the bed once it has itself been at rest for the
    settle time, and water without soil never rests.

    The bodies are labelled by a flood fill over the nodes of the particles'
    bounding box, so the cost is that of the flow's extent, not the grid's.

    The particles are ``data, state, n`` (:mod:`.bundles`), ``raster`` the
    :class:`.bundles.Raster` and ``const`` the :class:`.bundles.Constants`
    (``grav_accel``, ``rest_froude``).

    Returns
    -------
    int
        The number of bodies of flow (0 without soil particles).
    """
    x0, y0, dx, nrows, ncols = raster
    grav_accel = const.grav_accel
    rest_froude = const.rest_froude
    r0 = nrows
    r1 = -1
    c0 = ncols
    c1 = -1
    home = np.full(n, -1, dtype=np.int64)  # each debris particle's node; -1 for the rest
    for i in range(n):
        if data[SOIL, i] < debris * data[VOLUME, i] or state[i] == LEFT:
            continue
        node = node_of(data[X, i], data[Y, i], x0, y0, dx, nrows, ncols)
        if node < 0:
            continue
        home[i] = node
        r = node // ncols
        c = node % ncols
        r0 = min(r0, r)
        r1 = max(r1, r)
        c0 = min(c0, c)
        c1 = max(c1, c)
    if r1 < 0:
        return 0
    h = r1 - r0 + 1
    w = c1 - c0 + 1
    label = np.full(h * w, -2, dtype=np.int64)  # -2: no soil particle; -1: not yet labelled
    for i in range(n):
        node = home[i]
        if node >= 0:
            label[(node // ncols - r0) * w + node % ncols - c0] = -1
    stack = np.empty(h * w, dtype=np.int64)
    bodies = 0
    for seed in range(h * w):
        if label[seed] != -1:
            continue
        label[seed] = bodies
        top = 0
        stack[top] = seed
        top += 1
        while top > 0:
            top -= 1
            k = stack[top]
            r = k // w
            c = k % w
            for rr in range(max(r - reach, 0), min(r + reach + 1, h)):
                for cc in range(max(c - reach, 0), min(c + reach + 1, w)):
                    q = rr * w + cc
                    if label[q] == -1:
                        label[q] = bodies
                        stack[top] = q
                        top += 1
        bodies += 1
    # Per body: its volume, and the volume of its particles that move
    # faster than their rest speed. A body moves while a tenth of it does
    # (``moving_fraction``): not its centre of mass, which stands still in a
    # pile spreading evenly all round, and not any one particle, since a few
    # rattle against near-coincident neighbours (at a metre a second, for
    # minutes) inside a body that has stopped.
    sums = np.zeros((2, bodies))
    body = np.full(n, -1, dtype=np.int64)  # each debris particle's body
    for i in range(n):
        node = home[i]
        if node < 0:
            continue
        b = label[(node // ncols - r0) * w + node % ncols - c0]
        body[i] = b
        v = data[VOLUME, i]
        sums[0, b] += v
        if data[VX, i] ** 2 + data[VY, i] ** 2 > rest_speed_squared(data[DEPTH, i], grav_accel,
                                                                    rest_froude):
            sums[1, b] += v
    for i in range(n):
        b = body[i]
        if b >= 0 and sums[1, b] > moving_fraction * sums[0, b]:
            data[REST_TIME, i] = 0.0
    return bodies
