"""The traps of gpsr-language.md §1.5, each pinned down by a test.

The clash arena (``data/clash.yaml``) holds "white shirt" as an object, "orange" as a fruit
beside "orange juice", the room "laundry" beside "laundry table", "side table" beside "bedside
table", "dishwasher" beside "dishwasher tab", and "Paris" as a name and a location.
"""

from __future__ import annotations

import pytest


def kinds_and_args(fe, sentence):
    u = fe.understand(sentence)
    assert u.ok and u.method == "grammar", u.as_json()
    return [(c["kind"], c["args"]) for c in u.clauses]


# -- "take" as take versus guide ---------------------------------------------------------------
def test_take_an_object_is_take(clash):
    assert kinds_and_args(clash, "Take a cola from the side table and bring it to me") == [
        ("takeObjFromPlcmt", {"object": "cola", "from": "side table"}), ("deliverObjToMe", {})]


def test_take_a_name_is_guide(clash):
    assert kinds_and_args(clash, "Take Ana from the side table to the kitchen") == [
        ("guideNameFromBeacToBeac", {"name": "Ana", "from": "side table", "to": "kitchen"})]


def test_take_a_described_person_is_guide(clash):
    assert kinds_and_args(clash, "Take the person wearing a black t shirt from the exit to the bedroom") == [
        ("guideClothPrsFromBeacToBeac", {"color": "black", "clothes": "t shirt", "from": "exit", "to": "bedroom"})]


def test_take_it_versus_take_them_in_follow_ups(clash):
    assert kinds_and_args(clash, "Find a cola in the kitchen then take it and bring it to me")[1][0] == "takeObj"
    assert kinds_and_args(clash, "Meet Ana in the kitchen and take them to the exit")[1] == (
        "guidePrsToBeacon", {"to": "exit"})


# -- object versus category in one slot --------------------------------------------------------
@pytest.mark.parametrize("sentence,args", [
    ("Find a dish in the kitchen then take it and bring it to me", {"category": "dish", "room": "kitchen"}),
    ("Find a plate in the kitchen then take it and bring it to me", {"object": "plate", "room": "kitchen"}),
])
def test_object_or_category_in_one_slot(clash, sentence, args):
    assert kinds_and_args(clash, sentence)[0] == ("findObjInRoom", args)


def test_bring_me_takes_only_objects(clash):
    u = clash.understand("Bring me a dish from the kitchen table")
    assert not (u.ok and u.grammar == "gpsr")


# -- location versus room ------------------------------------------------------------------------
def test_room_versus_location_sharing_a_word(clash):
    assert kinds_and_args(clash, "Go to the laundry then find a cola and take it and bring it to me")[0] == (
        "goToLoc", {"room": "laundry"})
    assert kinds_and_args(clash, "Go to the laundry table then find a cola and take it and bring it to me")[0] == (
        "goToLoc", {"location": "laundry table"})
    assert kinds_and_args(clash, "Go to the kitchen table then find a plate and take it and bring it to me")[0] == (
        "goToLoc", {"location": "kitchen table"})


def test_room_where_a_placement_is_needed_is_an_error_naming_both(clash):
    u = clash.understand("Tell me how many drinks there are on the kitchen")
    assert not u.ok
    assert u.position == {"char": 41, "word": "kitchen", "index": 9}
    assert "a room" in u.error and u.expected == ["a placement location"]
    assert u.near == ["kitchen table"]


# -- "white shirt": object and clothing --------------------------------------------------------
def test_white_shirt_as_object(clash):
    assert kinds_and_args(clash, "Find a white shirt in the bedroom then take it and put it on the laundry table")[0] == (
        "findObjInRoom", {"object": "white shirt", "room": "bedroom"})


def test_white_shirt_as_clothing(clash):
    assert kinds_and_args(clash, "Escort the person wearing a white shirt from the exit to the kitchen") == [
        ("guideClothPrsFromBeacToBeac", {"color": "white", "clothes": "shirt", "from": "exit", "to": "kitchen"})]
    assert kinds_and_args(clash, "Tell me how many people in the laundry are wearing white shirts") == [
        ("countClothPrsInRoom", {"room": "laundry", "color": "white", "clothes": "shirts"})]


# -- "orange": colour, fruit, part of "orange juice" ---------------------------------------------
def test_orange_as_colour(clash):
    assert kinds_and_args(clash, "Greet the person wearing an orange coat in the kitchen and follow them")[0] == (
        "greetClothDscInRm", {"color": "orange", "clothes": "coat", "room": "kitchen"})


def test_orange_as_fruit_and_orange_juice(clash):
    assert kinds_and_args(clash, "Find an orange in the kitchen then take it and bring it to me")[0][1] == {
        "object": "orange", "room": "kitchen"}
    assert kinds_and_args(clash, "Find an orange juice in the kitchen then take it and bring it to me")[0][1] == {
        "object": "orange juice", "room": "kitchen"}


# -- "side table" versus "bedside table", "dishwasher" versus "dishwasher tab" -------------------
def test_longest_phrase_wins(clash):
    assert kinds_and_args(clash, "Take a cola from the bedside table and put it on the side table") == [
        ("takeObjFromPlcmt", {"object": "cola", "from": "bedside table"}), ("placeObjOnPlcmt", {"on": "side table"})]
    assert kinds_and_args(clash, "Take a dishwasher tab from the dishwasher and put it on the kitchen table")[0] == (
        "takeObjFromPlcmt", {"object": "dishwasher tab", "from": "dishwasher"})


# -- a name that is also a place ----------------------------------------------------------------
def test_a_name_that_is_also_a_location(clash):
    assert kinds_and_args(clash, "Take Paris from the Paris to the exit") == [
        ("guideNameFromBeacToBeac", {"name": "Paris", "from": "Paris", "to": "exit"})]
    assert kinds_and_args(clash, "Go to the Paris then meet Paris and follow them") == [
        ("goToLoc", {"location": "Paris"}), ("meetName", {"name": "Paris"}), ("followPrs", {})]


# -- overloaded verbs: tell, bring/give, meet ----------------------------------------------------
@pytest.mark.parametrize("sentence,kind", [
    ("Tell me how many drinks there are on the side table", "countObjOnPlcmt"),
    ("Tell me the name of the person in the kitchen", "tellPrsInfoInLoc"),
    ("Tell me what is the biggest object on the kitchen table", "tellObjPropOnPlcmt"),
    ("Tell the gesture of the person at the exit to the person at the entrance", "tellPrsInfoAtLocToPrsAtLoc"),
    ("Tell the time to the waving person in the kitchen", "talkInfoToGestPrsInRoom"),
    ("Bring me a cola from the side table", "bringMeObjFromPlcmt"),
    ("Meet Ana in the kitchen and follow them", "meetPrsAtBeac"),
    ("Meet Ana at the exit then find them in the bedroom", "meetNameAtLocThenFindInRm"),
])
def test_overloaded_verbs(clash, sentence, kind):
    assert kinds_and_args(clash, sentence)[0][0] == kind


def test_give_in_a_follow_up_is_deliver(clash):
    assert kinds_and_args(clash, "Take a cola from the side table and give it to Ana in the kitchen")[1] == (
        "deliverObjToNameAtBeac", {"name": "Ana", "room": "kitchen"})


# -- long person phrases that hold prepositions ------------------------------------------------
def test_person_phrase_with_prepositions(clash):
    assert kinds_and_args(clash, "Follow the person pointing to the left in the kitchen") == [
        ("followPrsAtLoc", {"gesture": "person pointing to the left", "room": "kitchen"})]


# -- grammar slips the generator makes -----------------------------------------------------------
@pytest.mark.parametrize("sentence", [
    "Guide the person wearing a orange sweater from the exit to the kitchen",
    "Find a orange in the kitchen then take it and bring it to me",
    "Find an plate in the kitchen then take it and bring it to me",
])
def test_article_slips_are_accepted(clash, sentence):
    assert clash.understand(sentence).method == "grammar"


# -- surface forms: letter case, final punctuation, commas ---------------------------------------
@pytest.mark.parametrize("sentence", [
    "GO TO THE KITCHEN THEN FIND A COLA AND TAKE IT AND BRING IT TO ME",
    "go to the kitchen then find a cola and take it and bring it to me.",
    "Go to the kitchen, then find a cola, and take it and bring it to me!",
])
def test_case_and_punctuation(clash, sentence):
    u = clash.understand(sentence)
    assert u.method == "grammar" and [c["kind"] for c in u.clauses] == ["goToLoc", "findObj", "takeObj", "deliverObjToMe"]


def test_canonical_case_is_kept(eindhoven):
    u = eindhoven.understand("grasp a drink from the tv table and put it on the dishwasher")
    assert u.clauses[0]["args"]["from"] == "TV table"


def test_duplicated_names_are_listed_once(arenas):
    assert arenas["eindhoven2024"].names.count("Robin") == 1
