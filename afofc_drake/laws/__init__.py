"""Drake-free maths of the controller: the fuzzy basis, the projection and the Lyapunov P, the robust
term, the reference's closed form. Plain numpy functions, tested on their own; the LeafSystems in
``afofc_drake.systems`` only wire ports to them."""
