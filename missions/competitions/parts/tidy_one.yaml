# yaml-language-server: $schema=../../homebot.schema.json
# One object of a tidying task (Storing Groceries, Tidy Up Here, EGPSR, Clean the Table): go to
# where things lie, take what is seen there, carry it to `to` or, when none is given, to where
# the arena says its category belongs (storage_location), and put it down. Ends `empty` when
# nothing is left to take (the repeat around it stops), `skipped` when this object could not be
# put away (the repeat goes on with the next one).
version: 1
name: tidy_one
description: Take one object from a place and put it where it belongs.
inputs:
  where: {type: any, doc: "the location to take objects from"}
  to: {type: any, default: null, doc: "where to put them (null: their category's location)"}
blackboard:
  item: {type: any, default: null}
  dest: {type: any, default: null}
  location: {type: any, default: null}
outcomes: [succeeded, skipped, empty]
success_outcomes: [succeeded, skipped]
initial: go
states:
  go:
    include: ../../tasks/navigate.yaml
    with: {to: $where}
    transitions: {succeeded: look, failed: empty}
  look:
    skill: detect_objects
    params: {location: $where}
    remap: {object: item}
    transitions: {succeeded: take, else: look_again}
  look_again:                        # recovery: one more look before the place counts as clear
    skill: detect_objects
    params: {location: $where}
    remap: {object: item}
    transitions: {succeeded: take, else: empty}
  take:
    include: ../../tasks/pick.yaml
    with: {object: $item}
    transitions: {succeeded: given, failed: skipped}
  given:
    skill: check
    params: {condition: "$to != null"}
    transitions: {succeeded: to_given, failed: belongs}
  to_given:
    skill: set
    params: {key: dest, value: $to}
    transitions: {succeeded: carry}
  belongs:
    skill: storage_location
    params: {value: $item}
    transitions: {succeeded: to_belongs, else: cannot}
  to_belongs:
    skill: set
    params: {key: dest, value: $location}
    transitions: {succeeded: carry}
  carry:
    include: ../../tasks/navigate.yaml
    with: {to: $dest}
    transitions: {succeeded: put, failed: cannot}
  put:
    include: ../../tasks/place.yaml
    with: {object: $item, "on": $dest}
    transitions: {succeeded: succeeded, failed: skipped}
  cannot:
    skill: say
    params: {text: "I could not put this object away."}
    transitions: {else: skipped}
