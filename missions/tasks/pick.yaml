# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `pick`: "get it", "take the cola". The object is `$it` (found by find_object)
# or a name; the robot looks again from where it stands (the object may have moved), searches
# elsewhere when it is gone, approaches again after a missed grasp, and reports aloud. A door the
# find_object before it opened (`opened`: the refrigerator) is closed after, grasped or not.
version: 1
name: pick
description: Grasp the object found (or named), re-perceiving, re-approaching, searching again.
inputs:
  object: {type: any, doc: "an object name, or $it"}
outputs:
  it: {type: any, doc: "the object as last seen (no default: on entry it is still what find_object saw, for the recovery)"}
  opened: {type: any, doc: "the placement find_object opened (`left_open` reads it); '' once closed here"}
blackboard:
  name: {type: str, default: ""}
  door: {type: str, default: "", doc: "the placement left open for this pick (closed at the end)"}
outcomes: [succeeded, failed]
initial: name_object
states:
  name_object:
    skill: name_of
    params: {value: $object}
    transitions: {succeeded: left_open, else: report}
  left_open:                         # find_object opened a door (the refrigerator) and saw it inside
    skill: left_open
    transitions: {open: inside_door, else: look_again}
  inside_door:
    skill: check
    params: {condition: "$it != null and $it.label == $name"}
    transitions: {succeeded: to_placement, failed: look_again}
  look_again:                        # from here: the object may have moved since it was found
    skill: find_object
    params: {what: $name, navigate: false, max_views: 3}
    remap: {object: it}
    transitions: {succeeded: grasp, else: seen_before}
  seen_before:                       # recovery: not in view again from here, but found just before:
    skill: check                     # pick approaches the pose seen and re-perceives it from close by
    params: {condition: "$it != null and $it.label == $name"}
    transitions: {succeeded: grasp_seen, failed: search_elsewhere}
  grasp_seen:
    skill: pick
    remap: {object: it}
    transitions: {succeeded: close_after, not_reachable: reapproach_door, grasp_failed: reapproach, else: search_elsewhere}
  search_elsewhere:                  # recovery: it is not in view any more
    skill: find_object
    params: {what: $name, max_locations: 3}
    remap: {object: it}
    transitions: {succeeded: grasp, else: report}
  grasp:
    skill: pick
    remap: {object: it}
    transitions:
      succeeded: close_after
      not_reachable: reapproach_door
      grasp_failed: reapproach
      not_found: search_elsewhere_once
      else: report
  reapproach_door:                   # inside an open door: the straight drive from beside the leaf
    skill: check                     # to the shelf is blocked; from the placement's approach pose it is not
    params: {condition: "$door != ''"}
    transitions: {succeeded: to_placement, failed: reapproach}
  to_placement:                      # in front of the open placement, square to its shelves
    skill: navigate
    params: {to: $door}
    transitions: {else: grasp_inside}
  grasp_inside:                      # from the side, under the shelf above (from above, a can in the
    skill: pick                      # refrigerator slipped out of a hand that met its top: eval seed 5;
                                     # the side grasp's base pose there collided: then any grasp)
    params: {access: side}
    remap: {object: it}
    transitions: {succeeded: close_after, not_reachable: grasp_again, else: report}
  reapproach:                        # recovery: drive to a better pose, grasp once more
    skill: approach
    remap: {object: it}
    transitions: {succeeded: grasp_again, else: report}
  grasp_again:
    skill: pick
    remap: {object: it}
    transitions: {succeeded: close_after, else: report}
  search_elsewhere_once:
    skill: find_object
    params: {what: $name, max_locations: 3}
    remap: {object: it}
    transitions: {succeeded: grasp_again, else: report}
  close_after:                       # the door find_object opened: shut it, the object in the hand
    skill: check
    params: {condition: "$door != ''"}
    transitions: {succeeded: close_door, failed: succeeded}
  close_door:                        # from the placement's approach pose the camera sees the leaf
    skill: navigate                  # (from beside the shelf it read 4 deg for a door 76 deg open)
    params: {to: $door}
    transitions: {else: close_it}
  close_it:
    skill: close_fridge
    params: {location: $door}
    transitions: {succeeded: mark_closed, else: say_open}
  say_open:                          # held, but the door stays open: say so and go on
    skill: say
    params: {text: "I have the ${name}, but I could not close the ${door}."}
    transitions: {else: mark_closed}
  mark_closed:
    skill: set
    params: {key: opened, value: ""}
    transitions: {else: succeeded}
  report:
    skill: say
    params: {text: "I could not pick up the ${name}."}
    transitions: {else: close_on_failure}
  close_on_failure:
    skill: check
    params: {condition: "$door != ''"}
    transitions: {succeeded: close_failed, failed: failed}
  close_failed:
    skill: navigate
    params: {to: $door}
    transitions: {else: close_it_failed}
  close_it_failed:
    skill: close_fridge
    params: {location: $door}
    transitions: {else: forget_failed}
  forget_failed:
    skill: set
    params: {key: opened, value: ""}
    transitions: {else: failed}
