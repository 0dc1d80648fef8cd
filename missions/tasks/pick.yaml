# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `pick`: "get it", "take the cola". The object is `$it` (found by find_object)
# or a name; the robot looks again from where it stands (the object may have moved), searches
# elsewhere when it is gone, approaches again after a missed grasp, and reports aloud.
version: 1
name: pick
description: Grasp the object found (or named), re-perceiving, re-approaching, searching again.
inputs:
  object: {type: any, doc: "an object name, or $it"}
outputs:
  it: {type: any, doc: "the object as last seen (no default: on entry it is still what find_object saw, for the recovery)"}
blackboard:
  name: {type: str, default: ""}
outcomes: [succeeded, failed]
initial: name_object
states:
  name_object:
    skill: name_of
    params: {value: $object}
    transitions: {succeeded: look_again, else: report}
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
    transitions: {succeeded: succeeded, not_reachable: reapproach, grasp_failed: reapproach, else: search_elsewhere}
  search_elsewhere:                  # recovery: it is not in view any more
    skill: find_object
    params: {what: $name, max_locations: 3}
    remap: {object: it}
    transitions: {succeeded: grasp, else: report}
  grasp:
    skill: pick
    remap: {object: it}
    transitions:
      succeeded: succeeded
      not_reachable: reapproach
      grasp_failed: reapproach
      not_found: search_elsewhere_once
      else: report
  reapproach:                        # recovery: drive to a better pose, grasp once more
    skill: approach
    remap: {object: it}
    transitions: {succeeded: grasp_again, else: report}
  grasp_again:
    skill: pick
    remap: {object: it}
    transitions: {succeeded: succeeded, else: report}
  search_elsewhere_once:
    skill: find_object
    params: {what: $name, max_locations: 3}
    remap: {object: it}
    transitions: {succeeded: grasp_again, else: report}
  report:
    skill: say
    params: {text: "I could not pick up the ${name}."}
    transitions: {else: failed}
