"""Arena vocabulary files (YAML) beyond the default simulated home, e.g. eindhoven2024.yaml."""
