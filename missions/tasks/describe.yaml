# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `describe`: "describe the person at the desk", "the biggest object on the desk".
# The sentence to report is `answer` (the language's `$answer`, said by a later `say`). Objects on a
# placement behind a door (the refrigerator) are looked at with the door opened, and it is closed after.
version: 1
name: describe
description: Describe a person's looks, or the objects somewhere; hand back answer.
inputs:
  person: {type: any, default: null}
  info: {type: any, default: null}
  what: {type: any, default: null}
  category: {type: any, default: null}
  property: {type: any, default: null}
  count: {type: any, default: null}
  where: {type: any, default: null}
outputs:
  answer: {type: any, default: null}
blackboard:
  name: {type: str, default: ""}
  door: {type: str, default: "", doc: "the placement opened here (closed at the end)"}
outcomes: [succeeded, failed]
initial: person_or_objects
states:
  person_or_objects:
    skill: check
    params: {condition: "$what == 'objects' or $category != null"}
    transitions: {succeeded: shut_where, failed: person_given}
  shut_where:                        # behind a door (the refrigerator): open it first, close it after
    skill: shut_placement
    params: {location: $where}
    transitions: {shut: open_it, else: name_category}
  open_it:
    skill: open_fridge
    params: {location: $where, arc_deg: 90}
    transitions: {succeeded: mark_open, else: report}
  mark_open:
    skill: set
    params: {key: door, value: $where}
    transitions: {else: back_in_front}
  back_in_front:                     # open_fridge leaves the robot beside the leaf: look in from the front
    skill: navigate
    params: {to: $where}
    transitions: {else: name_category}
  name_category:                     # "the largest object on the bookshelf" names no category: look for anything
    skill: name_of
    params: {value: $category}
    transitions: {succeeded: look_over, failed: look_over_all}
  person_given:                      # "tell me the pose of the person at the sink": the one find_person found
    skill: check
    params: {condition: "$person != null"}
    transitions: {succeeded: describe_given, failed: look_person}
  describe_given:
    skill: describe_person
    params: {person: $person}
    remap: {perception.description: answer}
    transitions: {succeeded: succeeded, failed: look_person}
  look_person:                       # all around: the person may stand beside or behind the robot
    skill: find_person
    params: {views: 9, step_deg: 40}
    transitions: {succeeded: describe_person, not_found: report}
  describe_person:
    skill: describe_person
    remap: {perception.description: answer}
    transitions: {succeeded: succeeded, failed: report}
  look_over:                         # the head looks over the placement (several views) into memory first:
    skill: find_object               # describe_objects reads what memory holds there ("could not see enough")
    params: {what: $name, location: $where, navigate: false, max_views: 5}
    transitions: {else: objects}
  look_over_all:                     # no category: every view is looked through (nothing is "found"), all into memory
    skill: find_object               # (find_object's `what` is a string: null stopped the task, eval seed 438)
    params: {what: objects, location: $where, navigate: false, max_views: 5}
    transitions: {else: objects}
  objects:
    skill: describe_objects
    params: {what: $category, superlative: $property, location: $where}
    transitions: {succeeded: succeeded, not_found: look_again, else: report}
  look_again:                        # recovery: what memory holds on the placement may be stale: look
    skill: describe_objects
    params: {what: $category, superlative: $property}
    transitions: {succeeded: succeeded, else: report}
  report:
    skill: say
    params: {text: "I could not see enough to describe it."}
    transitions: {else: failed}
