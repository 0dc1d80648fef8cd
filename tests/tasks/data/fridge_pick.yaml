# "get the cola from the refrigerator": the cola stands inside the shut refrigerator.
version: 1
name: fridge_pick
inputs:
  it: {type: any, default: null}
tasks:
  - {id: t1, kind: find_object, args: {object: cola, where: refrigerator}}
  - {id: t2, kind: pick, args: {object: cola}}
  - {id: t3, kind: count, args: {what: objects, category: drinks, where: refrigerator}}
policy: {on_failure: abort}
tasks_dir: ../../../missions/tasks
