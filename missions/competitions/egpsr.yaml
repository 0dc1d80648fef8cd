# yaml-language-server: $schema=../homebot.schema.json
# EGPSR-style discovery (RoboCup@Home Stage II), in part: the robot finds problems on its own -
# objects out of place on the announced placement go to their category's default location, and a
# person raising a hand in the announced room is approached and asked for their request, which
# the robot repeats back. Not done: carrying out the request (it is a GPSR command heard at run
# time), trash on the floor, penalties for solving one kind of problem twice. Scored from truth.
version: 1
name: egpsr
description: Put misplaced objects away; find a person raising a hand and take their request.
inputs:
  where: {type: str, default: coffee table, doc: "the placement to check for misplaced objects"}
  room: {type: str, default: kitchen, doc: "the room to look for people asking for help"}
blackboard:
  answer: {type: any, default: null}
outcomes: [succeeded, failed]
initial: tidy
states:
  tidy:
    repeat:
      include: parts/tidy_one.yaml
      with: {where: $where}
    times: 2
    transitions: {succeeded: to_room, else: to_room}
  to_room:
    include: ../tasks/navigate.yaml
    with: {to: $room}
    transitions: {succeeded: look, failed: done}
  look:
    skill: find_person
    params: {gesture: raising their right arm, views: 7}
    transitions: {succeeded: approach, not_found: look_any_hand}
  look_any_hand:
    skill: find_person
    params: {gesture: raising their left arm, views: 7}
    transitions: {succeeded: approach, not_found: done}
  approach:
    skill: go_to_person
    transitions: {succeeded: ask, else: ask}
  ask:
    skill: ask
    params: {question: "Hello, I saw you raise your hand. What can I do for you?"}
    transitions: {succeeded: repeat_back, no_answer: done}
  repeat_back:
    skill: say
    params: {text: "You asked me: ${answer}. I will tell the operator."}
    transitions: {else: done}
  done:
    skill: say
    params: {text: "I have finished my round."}
    transitions: {else: succeeded}
