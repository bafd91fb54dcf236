#!/usr/bin/env python3
"""Sizes of the largest C++ functions and files (issue 9's measure: functions a reader can hold
in their head). A brace scan, not a parser: a function is a top-level or class-level `{ ... }`
block whose opening line looks like a signature (ends in `)`, `) const`, `) override`, ...
before the brace); its size is its line count from signature to closing brace. Lambdas and
blocks inside functions count towards their function.

  /usr/bin/python3 scripts/function_sizes.py [--top N] [folders...]   (default: the sources but tests)
"""
import argparse
import pathlib
import re

SIGNATURE = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override|final)?\s*(->\s*[\w:<>, ]+)?\s*(:.*)?$")
SKIP = re.compile(r"^\s*(if|for|while|switch|catch|do|else|return)\b")


def strip(text):
    text = re.sub(r"//[^\n]*", "", text)
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    text = re.sub(r'R"\((.*?)\)"', lambda m: '""' + "\n" * m.group(0).count("\n"), text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
    text = re.sub(r"'(\\.|[^'\\\n])'", "''", text)
    return text


def functions(path):
    lines = strip(path.read_text(errors="replace")).split("\n")
    out, depth, stack = [], 0, []  # stack: (depth at open, start line, name or None)
    for number, line in enumerate(lines, 1):
        for i, ch in enumerate(line):
            if ch == "{":
                head = line[:i].rstrip()
                start = number
                if not head.strip():  # brace on its own line: the signature is above
                    j = number - 2
                    while j >= 0 and not lines[j].strip():
                        j -= 1
                    head, start = (lines[j].rstrip(), j + 1) if j >= 0 else ("", number)
                # A function: its signature ends the head, not inside another function. A
                # signature over several lines is walked back until its parentheses balance.
                k, sig = start - 1, head
                while k > 0 and sig.count("(") < sig.count(")"):
                    k -= 1
                    sig = lines[k] + " " + sig
                in_function = any(s[2] for s in stack)
                is_function = (not in_function and SIGNATURE.search(head.strip()) is not None
                               and not SKIP.match(sig) and "=" not in sig.split("(")[0])
                name = None
                if is_function:
                    found = re.findall(r"([\w:~]+|operator\S+?)\s*\(", sig)
                    name = found[0] if found else "?"
                    start = k + 1
                stack.append((depth, start, name))
                depth += 1
            elif ch == "}":
                depth -= 1
                if stack:
                    _, start, name = stack.pop()
                    if name:
                        out.append((number - start + 1, name, start))
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("folders", nargs="*",
                        default=["api", "apps", "continuation", "core", "output", "python", "models", "include"])
    args = parser.parse_args()
    root = pathlib.Path.cwd()  # run from the repository root
    files = [p for f in args.folders for p in sorted((root / f).rglob("*")) if p.suffix in (".cpp", ".hpp", ".h")]
    sizes, lengths = [], []
    for p in files:
        rel = p.relative_to(root)
        lengths.append((len(p.read_text(errors="replace").splitlines()), str(rel)))
        sizes += [(n, name, f"{rel}:{line}") for n, name, line in functions(p)]
    print(f"largest functions (lines, of {len(sizes)}):")
    for n, name, where in sorted(sizes, reverse=True)[: args.top]:
        print(f"  {n:5d}  {name}  {where}")
    print("largest files (lines):")
    for n, name in sorted(lengths, reverse=True)[: args.top]:
        print(f"  {n:5d}  {name}")


if __name__ == "__main__":
    main()
