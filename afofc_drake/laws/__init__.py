"""Drake-free maths of the loop: the fuzzy basis, the projection and the Lyapunov P, the robust term, the
reference's closed form, joint friction, the per-joint scale and budget, the home posture search, and the
controller's compiled arithmetic (``controller_kernel``: each part once, the basis, the projected laws, the robust
term and the torque's assembly, composed into the fused pass and called by the unfused blocks alike, held to the
numpy definitions by tests; ``kernel_cache`` loads them where a block calls them). Plain functions, tested on their
own; the blocks in ``afofc_drake.systems`` only wire ports to them."""
