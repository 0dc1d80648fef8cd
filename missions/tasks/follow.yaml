# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `follow`: "follow Alex to the kitchen", "follow them". The robot asks the person
# to walk and follows them with follow_person: the head keeps them in view while the base drives
# behind them (per-body-part concurrency inside the skill). When the person is lost the robot says
# so, looks around for them and follows again; when they stay lost it goes on to the place named
# (if any) and reports aloud. When the person stops at the place named, the robot steps in after
# them: 1 m behind a person who stopped just past a doorway is still the room before (eval seed
# 400: "follow Morgan from the desk to the hallway" ended in the office).
version: 1
name: follow
description: Follow a person to a place, keeping them in view; say so when they are lost.
inputs:
  person: {type: any, default: null}
  to: {type: any, default: null}
blackboard:
  name: {type: str, default: "you"}
outcomes: [succeeded, failed]
initial: name_person
states:
  name_person:
    skill: name_of
    params: {value: $person}
    transitions: {else: find}
  find:                              # the person to follow, in view before they are asked to walk
    skill: find_person
    params: {views: 5}
    transitions: {succeeded: has_destination, not_found: has_destination}
  has_destination:
    skill: check
    params: {condition: "$to != null"}
    transitions: {succeeded: start_to, failed: start}
  start_to:
    skill: say
    params: {text: "I will follow you, ${name}. Please walk to the ${to}."}
    transitions: {else: track}
  start:
    skill: say
    params: {text: "I will follow you, ${name}. Please walk ahead."}
    transitions: {else: track}
  track:
    skill: follow_person
    transitions: {succeeded: into_place, lost: lost, not_found: lost}  # nobody in view as they set off: as lost (eval seed 432)
  lost:                              # recovery: say so, look around, follow again
    skill: say
    params: {text: "I lost sight of ${name}. Please wait for me."}
    transitions: {else: search}
  search:
    skill: find_person
    params: {views: 7, step_deg: 45}
    transitions: {succeeded: go_on, not_found: catch_up_or_report}
  go_on:                             # the person waited where they were asked to: on they go
    skill: say
    params: {text: "I see you again, ${name}. Please go on."}
    transitions: {else: track_again}
  track_again:
    skill: follow_person
    transitions: {succeeded: into_place, else: catch_up_or_report}
  catch_up_or_report:
    skill: check
    params: {condition: "$to != null"}
    transitions: {succeeded: catch_up, failed: report}
  catch_up:                          # recovery: go on to the place named
    skill: navigate
    params: {to: $to}
    transitions: {succeeded: went_on, else: report}
  went_on:
    skill: say
    params: {text: "I lost ${name}; I went on to the ${to}."}
    transitions: {else: succeeded}
  into_place:
    skill: check
    params: {condition: "$to != null"}
    transitions: {succeeded: step_in, failed: close_in}
  close_in:                          # no place named: up to them, into the room they walked into (the
    skill: go_to_person              # robot stopped 1.8 m behind Jamie, in the doorway's other room: eval seed 471)
    params: {gap: 0.6}
    transitions: {else: arrived}
  step_in:                           # into the room (or to the place) the person walked to
    skill: navigate
    params: {to: $to}
    transitions: {else: arrived}
  arrived:
    skill: say
    params: {text: "I followed you, ${name}."}
    transitions: {else: succeeded}
  report:
    skill: say
    params: {text: "I could not follow ${name}."}
    transitions: {else: failed}
