"""Tab completion over an arena's vocabulary, multi-word names included.

Readline hands the completer only the word under the cursor ("ta" in "put it on the bedside
ta"), but arena names run over several words. :func:`complete` therefore looks at the last few
words before the cursor, finds the names that start with them, and returns what replaces the
current word: "table" for "bedside ta", "bedside table" for "bed".
"""

from __future__ import annotations

from collections.abc import Iterable


class Completer:
    """Completions of names (rooms, locations, objects, people, categories) and REPL commands."""

    def __init__(self, names: Iterable[str], commands: Iterable[str] = ()) -> None:
        self.names = sorted(set(names), key=str.lower)
        self.commands = sorted(commands)

    def complete(self, before_cursor: str, text: str) -> list[str]:
        """Replacements for ``text``, the word being typed at the end of ``before_cursor``."""
        if before_cursor.lstrip().startswith(":") and " " not in before_cursor.strip():
            return [c for c in self.commands if c.startswith(text)]
        words = before_cursor.split()
        if before_cursor.endswith(" ") or not words:
            words.append("")
        out: dict[str, None] = {}
        for back in range(min(4, len(words)), 0, -1):  # the longest phrase start first
            partial = " ".join(words[-back:]).lower()
            for name in self.names:
                if name.lower().startswith(partial) and (partial or back == 1):
                    name_words = name.split()
                    if len(name_words) < back:
                        continue
                    tail = " ".join(name_words[back - 1:])
                    out.setdefault(_keep_case(tail, text), None)
            if out:
                break
        return list(out)


def _keep_case(completion: str, typed: str) -> str:
    """Names keep the arena's case ("TV table"), except that what was typed stays as typed."""
    if typed and completion.lower().startswith(typed.lower()):
        return typed + completion[len(typed):]
    return completion
