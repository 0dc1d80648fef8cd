"""Navigation skills (filled in below as the controller lands)."""
