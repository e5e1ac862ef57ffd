"""Long scripted runs that check the product stays healthy: the app under a repeating script
of edits, resizes and camera moves (`app`), and the physics at the limits of valid configs
(`physics`). The tests run them briefly; `python -m game.bench.soak.run_app` and
`python -m game.bench.soak.run_physics` run them for hours and print the figures."""
