# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `guide`: "guide Alex to the kitchen". The robot asks the person to follow,
# drives there, and tells them they arrived; a blocked way is planned again.
version: 1
name: guide
description: Lead a person to a place, asking them to follow.
inputs:
  person: {type: any, default: null}
  to: {type: any, doc: "where to lead them"}
blackboard:
  name: {type: str, default: "you"}
outcomes: [succeeded, failed]
initial: name_person
states:
  name_person:
    skill: name_of
    params: {value: $person}
    transitions: {else: ask_to_follow}
  ask_to_follow:
    skill: say
    params: {text: "${name}, please follow me to the ${to}."}
    transitions: {else: lead}
  lead:
    skill: navigate
    params: {to: $to}
    transitions: {succeeded: arrived, blocked: wait_and_lead, goal_occupied: pause, else: report}
  pause:                             # recovery: someone stands where the robot would stop; a moment, then again
    skill: wait
    params: {seconds: 3}
    transitions: {else: wait_and_lead}
  wait_and_lead:                     # recovery: the way was blocked; wait, plan again
    skill: navigate
    params: {to: $to}
    transitions: {succeeded: arrived, else: report}
  arrived:
    skill: say
    params: {text: "We have arrived at the ${to}, ${name}."}
    transitions: {else: succeeded}
  report:
    skill: say
    params: {text: "Sorry ${name}, I cannot take you to the ${to}."}
    transitions: {else: failed}
