"""`swingball sweep`: a scene over a grid of parameters, headless; see docs/sweep.md."""
