#!/usr/bin/python3
"""The "Many skills" task of docs/robustness.md: tests/catalogue/files/base.json (the pick-and-place
teacher task) with its gripper skill `open` replaced by N copies (`open0` ... `open{N-1}`), every
path made absolute so that the manifest can be written anywhere.

usage: many_skills.py N OUT.json
"""
import copy
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FILES = os.path.join(HERE, "..", "tests", "catalogue", "files")


def many_skills(n):
    base = json.load(open(os.path.join(FILES, "base.json")))

    def absolute(path):
        return os.path.normpath(os.path.join(FILES, path))

    base["robot"] = absolute(base["robot"])
    for skill in base["skills"]:
        if "network_file" in skill["config"]:
            skill["config"]["network_file"] = absolute(skill["config"]["network_file"])
    training = base["training"]
    training["demonstrations"] = [absolute(p) for p in training["demonstrations"]]
    gripper = next(s for s in base["skills"] if s["name"] == "open")
    skills = [s for s in base["skills"] if s["name"] != "open"]
    for i in range(n):
        copy_i = copy.deepcopy(gripper)
        copy_i["name"] = "open%d" % i
        skills.append(copy_i)
    base["skills"] = skills
    return base


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__.strip())
    with open(sys.argv[2], "w") as f:
        json.dump(many_skills(int(sys.argv[1])), f, indent=1)
