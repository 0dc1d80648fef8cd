# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `count`: "how many people are waving in the kitchen", "how many drinks are on
# the desk". The robot is at the place (the language drives there first); people are counted by
# looking around, objects from what perception sees and remembers on the placement, after the
# head looked it over (one frame from the approach pose missed the cleaner on the hallway cabinet). `count`.
# A placement behind a door (the refrigerator) is opened first and closed after.
version: 1
name: count
description: Count objects or people where the robot is; hand back count.
inputs:
  what: {type: any, default: objects, doc: "persons or objects"}
  category: {type: any, default: null}
  object: {type: any, default: null}
  gesture: {type: any, default: null}
  pose: {type: any, default: null}
  gender: {type: any, default: null}
  color: {type: any, default: null}
  clothes: {type: any, default: null}
  rank: {type: any, default: null}
  group: {type: any, default: null}
  where: {type: any, default: null}
outputs:
  count: {type: any, default: 0}
blackboard:
  name: {type: str, default: ""}
  door: {type: str, default: "", doc: "the placement opened here (closed at the end)"}
outcomes: [succeeded, failed]
initial: people_or_objects
states:
  people_or_objects:
    skill: check
    params: {condition: "$what == 'persons' or $what == 'people'"}
    transitions: {succeeded: count_people, failed: name_object}
  count_people:                      # all around (people stand beside and behind the robot), each once, in the room
    skill: count_people_around
    params: {gesture: $gesture, pose: $pose, gender: $gender, colour: $color, clothing: $clothes, room: $where}
    remap: {perception.count: count}
    transitions: {succeeded: succeeded}
  name_object:
    skill: name_of
    params: {value: $object}
    transitions: {succeeded: shut_where, failed: name_category}
  name_category:
    skill: name_of
    params: {value: $category}
    transitions: {succeeded: shut_where, failed: report}
  shut_where:                        # behind a door (the refrigerator): open it first, close it after
    skill: shut_placement
    params: {location: $where}
    transitions: {shut: open_it, else: look_over}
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
    transitions: {else: look_over}
  look_over:                         # the head looks over the placement (several views) into memory first
    skill: find_object
    params: {what: $name, location: $where, navigate: false, max_views: 5}
    transitions: {else: count_objects}
  count_objects:
    skill: count_objects
    params: {what: $name, location: $where}
    transitions: {succeeded: close_ok, failed: report}
  report:
    skill: say
    params: {text: "I could not count them."}
    transitions: {else: close_failed}
  close_ok:                          # the door opened here is shut again
    skill: check
    params: {condition: "$door != ''"}
    transitions: {succeeded: close_it, failed: succeeded}
  close_it:
    skill: close_fridge
    params: {location: $door}
    transitions: {else: succeeded}
  close_failed:
    skill: check
    params: {condition: "$door != ''"}
    transitions: {succeeded: close_it_failed, failed: failed}
  close_it_failed:
    skill: close_fridge
    params: {location: $door}
    transitions: {else: failed}
