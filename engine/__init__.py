"""homebot's orchestration core.

The engine knows no robot, no simulator and no numpy-heavy code (DESIGN.md). It finds skills,
robots, backends and arenas only through the plug-in registries in :mod:`engine.registry`.
"""
