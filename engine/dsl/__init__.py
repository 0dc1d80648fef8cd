"""The YAML mission DSL: safe loading with positions, the format's models, the static validator,
the builder that turns a proven-sound file into the runtime's machines, and graph export.

Nothing in a mission file can import or run Python: skills are found by registered name only.
"""

from engine.dsl.source import Document, Mark, load_file, load_text

__all__ = ["Document", "Mark", "load_file", "load_text"]
