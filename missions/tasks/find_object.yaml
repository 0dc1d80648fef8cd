# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `find_object`: "find a cola in the kitchen", "... the biggest drink on the desk".
# Looks where the command says first, then searches elsewhere (memory, the category's default
# location, the placements of the room), and reports aloud when it gives up. The object found is
# handed back as `it` (the language's `$it`) for pick, place and give. A place behind a door (the
# refrigerator) is opened first and left open for the pick (handed back as `opened`; pick closes
# it); found nothing there, the robot closes it before it searches elsewhere.
version: 1
name: find_object
description: Find an object (or one of a category) where said, else elsewhere; hand it back as `it`.
inputs:
  object: {type: any, default: null, doc: "an object name, or $it"}
  category: {type: any, default: null, doc: "a category (drinks) when no object is named"}
  where: {type: any, default: null, doc: "a location or room to look first"}
  candidates: {type: any, default: null, doc: "the locations the language thinks likely"}
  count: {type: any, default: null}
  position: {type: any, default: null}
  relation: {type: any, default: null}
  reference: {type: any, default: null}
  property: {type: any, default: null}
  color: {type: any, default: null}
outputs:
  it: {type: any, default: null, doc: "the object found (perception's ObjectPose)"}
  opened: {type: any, default: "", doc: "the placement this task opened and left open (pick closes it), else ''"}
blackboard:
  name: {type: str, default: ""}
outcomes: [succeeded, failed]
initial: name_object
states:
  name_object:
    skill: name_of
    params: {value: $object}
    transitions: {succeeded: where_said, failed: name_category}
  name_category:
    skill: name_of
    params: {value: $category}
    transitions: {succeeded: where_said, failed: report}
  where_said:                        # no place said ("bring me the decorations"): the search straight away
    skill: check                     # (a first look at the search's first place, then the search from it
    params: {condition: "$where != null"}  # again, looked there twice: 200 s went by, eval seed 405)
    transitions: {succeeded: shut_where, failed: search_elsewhere}
  shut_where:                        # behind a door (the refrigerator): open it first
    skill: shut_placement
    params: {location: $where}
    transitions: {shut: open_it, room: look_in_room, else: look_where_said}
  look_in_room:                      # a room said ("the plate in the hallway"): its placements, one by one
    skill: find_object               # (looked at from the room's centre, the plate on the hallway cabinet was
    params: {what: $name, room: $where, max_locations: 4}  # not seen; the search went to the kitchen: seed 511)
    remap: {object: it}
    transitions: {succeeded: succeeded, else: search_elsewhere}
  open_it:                           # 90 deg: at the 72 deg default the apartment's leaf stands in the
    skill: open_fridge               # footprint of a base reaching a shelf near the hinge (eval seed 5)
    params: {location: $where, arc_deg: 90}
    transitions: {succeeded: mark_open, else: report_shut}
  mark_open:
    skill: set
    params: {key: opened, value: $where}
    transitions: {else: look_where_said}
  look_where_said:
    skill: find_object
    params: {what: $name, location: $where, max_locations: 1}
    remap: {object: it}
    transitions: {succeeded: succeeded, else: close_before_search}
  close_before_search:               # not in there: shut what this task opened, then look elsewhere
    skill: check
    params: {condition: "$opened != ''"}
    transitions: {succeeded: close_it, failed: search_elsewhere}
  close_it:
    skill: close_fridge
    params: {location: $opened}
    transitions: {else: mark_closed}
  mark_closed:
    skill: set
    params: {key: opened, value: ""}
    transitions: {else: search_elsewhere}
  search_elsewhere:                  # recovery: memory, the category's default location, the room
    skill: find_object
    params: {what: $name, max_locations: 4}
    remap: {object: it}
    transitions: {succeeded: succeeded, else: report}
  report_shut:                       # recovery: tell the operator why, aloud
    skill: say
    params: {text: "I could not open the ${where} to find the ${name}."}
    transitions: {else: failed}
  report:                            # recovery: tell the operator why, aloud
    skill: say
    params: {text: "I could not find the ${name}."}
    transitions: {else: failed}
