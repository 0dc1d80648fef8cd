# yaml-language-server: $schema=../homebot.schema.json
# World Robot Summit Partner Robot Challenge, Bring Me: on the operator's instruction, fetch the
# named object from the named room and hand it over (or put it down next to the operator).
# Scored from the world's truth: the object delivered to the operator, or at least picked up.
version: 1
name: bring_me
description: Fetch an object from a room and hand it to the operator.
inputs:
  object: {type: str, default: cola}
  room: {type: str, default: kitchen}
outcomes: [succeeded, failed]
initial: to_room
states:
  to_room:
    include: ../tasks/navigate.yaml
    with: {to: $room}
    transitions: {succeeded: find, failed: find}
  find:
    include: ../tasks/find_object.yaml
    with: {object: $object, where: $room}
    remap: {it: found}
    transitions: {succeeded: take, failed: failed}
  take:
    include: ../tasks/pick.yaml
    with: {object: $found}
    remap: {it: carried}           # its own key (onto `found` would also work: an input keeps its value)
    transitions: {succeeded: back, failed: failed}
  back:
    include: ../tasks/navigate.yaml
    with: {to: operator}
    transitions: {succeeded: hand_over, failed: hand_over}
  hand_over:
    include: ../tasks/give.yaml
    with: {object: $object, to: operator}
    transitions: {succeeded: succeeded, failed: failed}
blackboard:
  found: {type: any, default: null}
  carried: {type: any, default: null}
