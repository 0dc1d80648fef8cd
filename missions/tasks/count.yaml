# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `count`: "how many people are waving in the kitchen", "how many drinks are on
# the desk". The robot is at the place (the language drives there first); people are counted by
# looking around, objects from what perception sees and remembers on the placement, after the
# head looked it over (one frame from the approach pose missed the cleaner on the hallway cabinet). `count`.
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
    transitions: {succeeded: look_over, failed: name_category}
  name_category:
    skill: name_of
    params: {value: $category}
    transitions: {succeeded: look_over, failed: report}
  look_over:                         # the head looks over the placement (several views) into memory first
    skill: find_object
    params: {what: $name, location: $where, navigate: false, max_views: 5}
    transitions: {else: count_objects}
  count_objects:
    skill: count_objects
    params: {what: $name, location: $where}
    transitions: {succeeded: succeeded, failed: report}
  report:
    skill: say
    params: {text: "I could not count them."}
    transitions: {else: failed}
