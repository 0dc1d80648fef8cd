"""Thousands of generated sentences, from the specification's templates, over two arenas.

The generator (``sentence_gen.py``) builds each sentence and its expected clause chain without
the parser; every sentence must parse with the current-generation grammar into exactly that
chain of kinds and arguments, and expand into tasks.
"""

from __future__ import annotations

from collections import Counter

import pytest
from sentence_gen import OBJECTS, PEOPLE, Generator

N = 2500


@pytest.mark.parametrize("arena_name", ["apartment", "eindhoven2024"])
def test_generated_sentences_parse_into_their_clause_chain(arena_name, arenas):
    from engine.language import FrontEnd

    fe = FrontEnd(arenas[arena_name], use_fallback=False)
    gen = Generator(arenas[arena_name], seed=2024)
    kinds_seen: Counter[str] = Counter()
    chains: set[tuple[str, ...]] = set()
    for _ in range(N):
        sample = gen.sample()
        u = fe.understand(sample.sentence)
        assert u.ok, (sample.sentence, u.as_json())
        assert (u.method, u.grammar) == ("grammar", "gpsr"), sample.sentence
        assert u.clauses == sample.clauses, sample.sentence
        assert u.steps, sample.sentence
        kinds_seen.update(c["kind"] for c in u.clauses)
        chains.add(tuple(c["kind"] for c in u.clauses))
    from engine.language import kinds

    assert set(kinds_seen) == set(kinds.CURRENT), set(kinds.CURRENT) - set(kinds_seen)
    assert len(chains) >= 50  # the generator has 58 distinct chains


def test_every_main_kind_is_generated(arenas):
    gen = Generator(arenas["apartment"], seed=1)
    for kind in sorted(set(PEOPLE) | set(OBJECTS)):
        sample = gen.command(kind)
        assert sample.clauses[0]["kind"] == kind


def test_every_expansion_ends_with_the_operator_for_counting_and_telling(arenas):
    """Counting and telling imply a return to the operator and a spoken answer."""
    from engine.language import FrontEnd

    fe = FrontEnd(arenas["eindhoven2024"], use_fallback=False)
    gen = Generator(arenas["eindhoven2024"], seed=7)
    for kind in ("countObjOnPlcmt", "countPrsInRoom", "countClothPrsInRoom", "tellPrsInfoInLoc",
                 "tellObjPropOnPlcmt", "tellCatPropOnPlcmt"):
        for _ in range(20):
            steps = fe.understand(gen.command(kind).sentence).steps
            assert steps[-2] == {"kind": "navigate", "args": {"to": "operator"}}
            assert steps[-1]["kind"] == "say" and steps[-1]["args"]["to"] == "operator"


@pytest.mark.parametrize("arena_name", ["apartment", "eindhoven2024"])
def test_generated_2019_sentences(arena_name, arenas):
    """The 2016-2019 surface (polite prefixes, serial commas) over two arenas."""
    from sentence_gen import Generator2019

    from engine.language import FrontEnd

    fe = FrontEnd(arenas[arena_name], use_fallback=False)
    gen = Generator2019(arenas[arena_name], seed=2019)
    for _ in range(1000):
        sample = gen.sample()
        u = fe.understand(sample.sentence)
        assert u.ok and (u.method, u.grammar) == ("grammar", "gpsrcmdgen"), (sample.sentence, u.as_json())
        assert u.clauses == sample.clauses, sample.sentence
        assert u.steps, sample.sentence


def test_the_same_grammar_under_earley_gives_the_same_clauses(arenas):
    """The benchmark's baseline is the same generated grammar, not another one."""
    from engine.language.build import build, earley_parser
    from engine.language.lexicon import words

    sys_path_benchmark = __import__("pathlib").Path(__file__).resolve().parents[2] / "benchmarks"
    import importlib.util

    spec = importlib.util.spec_from_file_location("parse_speed", sys_path_benchmark / "parse_speed.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    arena = arenas["eindhoven2024"]
    lalr = build("gpsr", arena)
    earley, builder = earley_parser("gpsr", arena)
    gen = Generator(arena, seed=5)
    for _ in range(25):
        s = gen.sample().sentence
        text = " ".join(w for w, _ in words(s) if w != ",")
        assert bench._evaluate(earley.parse(text), builder) == lalr.parse(s), s


def test_all_58_chains_of_the_generator_parse(apartment):
    """gpsr-language.md §1.1: 23 main kinds, 13 follow-ups, 58 distinct chains in total."""
    gen = Generator(apartment.arena, seed=11)
    chains: dict[tuple[str, ...], str] = {}
    for _ in range(30000):
        sample = gen.sample()
        chains.setdefault(tuple(c["kind"] for c in sample.clauses), sample.sentence)
    assert len(chains) == 58
    assert max(len(c) for c in chains) == 4  # goToLoc>findObj>takeObj>placeObjOnPlcmt and its kin
    for chain, sentence in chains.items():
        assert tuple(c["kind"] for c in apartment.understand(sentence).clauses) == chain
