# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `give`: "bring it to me", "give it to Alex". The robot is in front of the
# person (the language drives there first): it faces them, holds the object out, says so, and
# lets go when the wrist feels them pull (hand_over); nobody pulling, it keeps it held out and
# asks them to take it; the arm stows while it says thanks.
version: 1
name: give
description: Hand what is held to a person in front of the robot.
inputs:
  object: {type: any, default: null}
  to: {type: any, default: null, doc: "operator, a name, or $them"}
blackboard:
  name: {type: str, default: "object"}
  person: {type: any, default: null, doc: "the person found to hand to (hand_over looks there first)"}
outcomes: [succeeded, failed]
initial: name_object
states:
  name_object:
    skill: name_of
    params: {value: $object}
    transitions: {else: find_them}
  find_them:                         # the head finds the person to hand to
    skill: find_person
    params: {views: 3}
    remap: {perception.person: person}
    transitions: {succeeded: hold_out, not_found: call}
  call:                              # recovery: ask the person to come
    skill: say
    params: {text: "Please come in front of me to take the ${name}."}
    transitions: {else: hold_out}
  hold_out:
    skill: move_hand_to
    params: {offset: [0.15, 0.0, 0.0]}
    transitions: {else: offer}
  offer:
    skill: say
    params: {text: "Here is the ${name}. Please take it."}
    transitions: {else: hand_over}
  hand_over:                         # let go only when the wrist feels the person pull (the hand opened
    skill: hand_over                 # after 2 s whoever was there, and the mug fell to the floor half a
    params: {timeout: 10.0}          # metre from the operator: eval seeds 515, 523, 524)
    transitions: {succeeded: stow_and_thank, no_pull: keep_holding, not_found: keep_holding, else: report}
  keep_holding:                      # nobody took it: it stays held out, not dropped
    skill: say
    params: {text: "Please take the ${name} from my hand."}
    transitions: {else: succeeded}
  stow_and_thank:                    # per-body-part concurrency: the arm stows while the robot speaks
    parallel:
      - {skill: arm_pose, params: {pose: go}}
      - {skill: say, params: {text: "Thank you."}}
    policy: {success: one}
    transitions: {else: succeeded}
  report:
    skill: say
    params: {text: "I could not hand over the ${name}."}
    transitions: {else: failed}
