"""Generic analysis of ``dx/dt = f(x, p)``: equilibria, continuation, fold/Hopf points,
Lyapunov coefficients (:mod:`.continuation`) and simulation (:mod:`.simulate`)."""
