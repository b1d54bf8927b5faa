"""Drake-free maths of the loop: the fuzzy basis, the projection and the Lyapunov P, the robust term, the
reference's closed form, joint friction, the per-joint scale and budget, the home posture search, and their
numba kernels (``kernels``: compiled twins of the numpy definitions, held to them by tests). Plain functions,
tested on their own; the blocks in ``afofc_drake.systems`` only wire ports to them."""
