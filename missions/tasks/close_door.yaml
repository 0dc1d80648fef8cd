# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `close_door`: "close the bedroom door". A door named is closed by name; a room's
# door is "<room> door" of the world. The robot pushes the leaf shut from the room it opens into
# (the robot drives into that room first when the command names it; the close_door skill);
# a stuck or unreachable door is tried once more; then the robot asks a
# person to close it and reports the failure.
version: 1
name: close_door
description: Close a door by name or the door into a room; ask for help when it will not close.
inputs:
  door: {type: any, default: null}
  to: {type: any, default: null, doc: "the room the door opens into"}
blackboard:
  door_name: {type: str, default: ""}
outcomes: [succeeded, failed]
initial: named
states:
  named:
    skill: check
    params: {condition: "$door != null"}
    transitions: {succeeded: name_door, failed: room_door}
  name_door:
    skill: name_of
    params: {value: $door}
    remap: {name: door_name}
    transitions: {succeeded: close, failed: report}
  room_door:
    skill: name_of
    params: {value: "${to} door"}
    remap: {name: door_name}
    transitions: {succeeded: into_room, failed: report}
  into_room:                         # the leaf is pushed shut from the room it opens into
    skill: navigate
    params: {to: $to}
    transitions: {else: close}
  close:
    skill: close_door
    params: {door: $door_name}
    transitions: {succeeded: succeeded, door_stuck: close_again, not_reachable: close_again, else: ask_help}
  close_again:                       # recovery: once more
    skill: close_door
    params: {door: $door_name}
    transitions: {succeeded: succeeded, else: ask_help}
  ask_help:                          # recovery: ask a person
    skill: say
    params: {text: "I cannot close the ${door_name}. Could someone please close it for me?"}
    transitions: {else: failed}
  report:
    skill: say
    params: {text: "I do not know which door to close."}
    transitions: {else: failed}
