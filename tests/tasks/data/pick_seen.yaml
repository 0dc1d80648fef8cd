# "get the cola" right after the cola was found: the queue's `it` holds what find_object saw.
version: 1
name: pick_seen
inputs:
  it: {type: any, default: null}
tasks:
  - {id: t1, kind: pick, args: {object: cola}}
policy: {on_failure: abort}
tasks_dir: ../../../missions/tasks
