# yaml-language-server: $schema=../homebot.schema.json
# Task machine of `find_person`: "find the waving person in the bedroom", "meet Alex at the desk",
# "everyone in the living room" (count=all). The language drives to the place first; the robot
# looks around from there (the head pans; the MSR-1 turns), looks again from the place's approach
# pose when nobody matched, and asks a person their name when it is told whom to meet (a name is
# only known once the person said it). The person found is `them`; everyone found `people`.
version: 1
name: find_person
description: Find a person by name or looks where said; everyone there for count=all.
inputs:
  name: {type: any, default: null}
  gesture: {type: any, default: null}
  pose: {type: any, default: null}
  gender: {type: any, default: null}
  color: {type: any, default: null}
  clothes: {type: any, default: null}
  rank: {type: any, default: null}
  group: {type: any, default: null}
  where: {type: any, default: null}
  count: {type: any, default: null}
outputs:
  them: {type: any, default: null, doc: "the person found (perception's Person)"}
  people: {type: any, default: [], doc: "everyone found, for count=all"}
outcomes: [succeeded, failed]
initial: everyone
states:
  everyone:
    skill: check
    params: {condition: "$count == 'all'"}
    transitions: {succeeded: look_all, failed: named}
  look_all:                          # everyone all around, each once (one view missed those beside the robot)
    skill: count_people_around
    params: {gesture: $gesture, pose: $pose, gender: $gender, colour: $color, clothing: $clothes, room: $where}
    remap: {perception.people: people}
    transitions: {succeeded: anyone_there}
  anyone_there:
    skill: check
    params: {condition: "len($people) > 0"}
    transitions: {succeeded: succeeded, failed: report}
  named:
    skill: check
    params: {condition: "$name != null"}
    transitions: {succeeded: look_named, failed: look}
  look_named:                        # someone met before is known by their looks
    skill: find_person
    params: {name: $name}
    remap: {perception.person: them}
    transitions: {succeeded: succeeded, not_found: look_anyone}
  look_anyone:                       # all around: the person may stand beside or behind the robot
    skill: find_person
    params: {gesture: $gesture, pose: $pose, gender: $gender, colour: $color, clothing: $clothes, views: 9, step_deg: 40}
    remap: {perception.person: them}
    transitions: {succeeded: face_them, not_found: report}
  face_them:                         # in front of the one seen, so the one asked is the one who answers
    skill: go_to_person
    params: {person: $them}
    transitions: {else: ask_name}
  ask_name:                          # recovery: ask the person
    skill: ask
    params: {question: "Hello, I am looking for ${name}. What is your name?", expect: name}
    transitions: {succeeded: is_it, no_answer: report}
  is_it:
    skill: check
    params: {condition: "$answer == $name"}
    transitions: {succeeded: remember, failed: not_them}
  not_them:
    skill: say
    params: {text: "Thank you. I am looking for ${name}."}
    transitions: {else: failed}
  remember:
    skill: remember_person_name
    params: {name: "${name}"}
    remap: {perception.person: them}
    transitions: {succeeded: greet, failed: greet}
  greet:
    skill: say
    params: {text: "Nice to meet you, ${name}."}
    transitions: {else: succeeded}
  look:
    skill: find_person
    params: {gesture: $gesture, pose: $pose, gender: $gender, colour: $color, clothing: $clothes, height: $rank}
    remap: {perception.person: them}
    transitions: {succeeded: succeeded, not_found: look_wider}
  look_wider:                        # recovery: look again, more headings
    skill: find_person
    params: {gesture: $gesture, pose: $pose, gender: $gender, colour: $color, clothing: $clothes, height: $rank, views: 9, step_deg: 40}
    remap: {perception.person: them}
    transitions: {succeeded: succeeded, not_found: report}
  report:
    skill: say
    params: {text: "I could not find the person I was looking for."}
    transitions: {else: failed}
