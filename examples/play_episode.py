#!/usr/bin/env python3
"""Plays one assembly episode through `rarl serve`, standard library only.

The robot does what the service recommends; the human, here, reworks what is defective, else
starts the first operation still to do that the service accepts (out of order, that is a
mistake), else waits: a stand-in for the cell's real human, whose actions a controller reports.

  rarl serve runs/gearbox-robust --port 8080 &
  python3 examples/play_episode.py http://127.0.0.1:8080 gearbox-robust
"""
import json
import sys
import urllib.request


def call(base, method, path, body=None):
    data = json.dumps(body).encode() if body is not None else None
    request = urllib.request.Request(base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(request) as reply:
            return json.load(reply)
    except urllib.error.HTTPError as e:
        raise SystemExit(f"{method} {path}: {e.code} {json.load(e)['error']}")


def main():
    base, policy = sys.argv[1], sys.argv[2]
    session = call(base, "POST", "/v1/sessions", {"policy": policy})
    sid, state = session["session"], session["state"]
    while not (state["terminated"] or state["truncated"]):
        agents = state["agents"]
        if agents["robot"]["decides"]:
            action = call(base, "GET", f"/v1/sessions/{sid}/next")["action"]
            reply = call(base, "POST", f"/v1/sessions/{sid}/actions", {"agent": "robot", "action": action})
        else:
            tries = [f"rework:{op['id']}" for op in state["operations"] if op["status"] == "defective"]
            tries += [f"start:{op['id']}" for op in state["operations"] if op["status"] == "todo"]
            reply = None
            for action in tries + ["wait"]:
                body = json.dumps({"agent": "human", "action": action}).encode()
                request = urllib.request.Request(base + f"/v1/sessions/{sid}/actions", data=body, method="POST")
                try:
                    with urllib.request.urlopen(request) as r:
                        reply = json.load(r)
                    break
                except urllib.error.HTTPError as e:
                    if e.code != 409:  # refused: try the next one
                        raise
        for record in reply.get("records", []):
            print(f"t={record['t']:>3}  {record['agent']:<5} {record['event']:<9} {record['action']}")
        state = reply["state"]
    print(f"assembled at t = {state['t']}")
    call(base, "DELETE", f"/v1/sessions/{sid}")


if __name__ == "__main__":
    main()
