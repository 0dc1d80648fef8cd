# yaml-language-server: $schema=../homebot.schema.json
# RoboCup@Home Carry My Luggage (simplified): the operator stands by their bags and says which one
# to carry (the rulebook's pointing is asked in words here: the gesture reading is not done); the
# robot picks it up, follows the operator to where they go (the car outside becomes a room of the
# home) and puts the bag down there. Scored per part from the world's truth.
version: 1
name: carry_my_luggage
description: Take the operator's bag and follow them to their destination.
inputs:
  place: {type: str, default: hallway cabinet, doc: "where the bags stand"}
  operator: {type: str, default: operator}
  destination: {type: str, default: kitchen, doc: "where the operator walks (the referee's set-up)"}
blackboard:
  answer: {type: any, default: null}
  found: {type: any, default: null}
  carried: {type: any, default: null}
outcomes: [succeeded, failed]
initial: to_bags
states:
  to_bags:
    include: ../tasks/navigate.yaml
    with: {to: $place}
    transitions: {succeeded: which, failed: failed}
  which:
    include: ../tasks/ask.yaml
    with: {question: "Which bag should I carry?"}
    remap: {answer: answer}
    transitions: {succeeded: find_bag, failed: failed}
  find_bag:
    include: ../tasks/find_object.yaml
    with: {object: $answer, where: $place}
    remap: {it: found}
    transitions: {succeeded: take, failed: failed}
  take:
    include: ../tasks/pick.yaml
    with: {object: $found}
    remap: {it: carried}           # its own key (onto `found` would also work: an input keeps its value)
    transitions: {succeeded: follow, failed: failed}
  follow:
    include: ../tasks/follow.yaml
    with: {person: $operator, to: $destination}
    transitions: {succeeded: put_down, failed: failed}
  put_down:                          # the bag goes on the floor in front of the operator
    skill: gripper
    params: {command: open}
    transitions: {else: thank}
  thank:
    skill: say
    params: {text: "Here is your bag."}
    transitions: {else: succeeded}
