"""Instruction counts of the callgrind regions of a kdpack program.

A program built with benchmarks/cases/callgrind_region.hpp (kdpack-count-instructions,
kdpack-traversal-stats --count) prints "case <name> units=<n> unit=<unit>" for every region
and, under valgrind's callgrind, dumps each region as its own profile. count_cases() runs such
a program with collection off outside the regions and returns, per case, the instructions
counted in it (callgrind's Ir: executed instructions, noise-free) in total and per function.

A case counts the instructions executed by kdpack's code: the measuring code around the calls
(benchmarks/cases, namespace kdpack::cases, including the std::function wrappers of its
lambdas, and main) is left out, so that a box test of ~20 instructions is not diluted by
the ~20 of its loop and call.

A function's count is its self cost: the instructions executed in its own machine code, which
includes everything the compiler inlined into it. So when a kernel stops inlining its SIMD
helpers, its own count drops and the helpers appear as new functions; when a loop stops being
vectorized, the count of the function holding the loop grows.
"""
import dataclasses
import os
import re
import shutil
import subprocess
import tempfile

CASE_LINE = re.compile(r"^case (\S+) units=(\d+) unit=(\w+)$", re.M)
TRIGGER = re.compile(r"^desc: Trigger: Client Request: (.*)$", re.M)
SUMMARY = re.compile(r"^summary: (\d+)$", re.M)
# Exit status of kdpack-count-instructions for an ISA this machine cannot run.
UNSUPPORTED_ISA = 3


class CountError(Exception):
    """The program failed, or its output and profiles do not match."""


class UnsupportedIsa(CountError):
    """The machine (or valgrind's CPU) cannot run the ISA."""


@dataclasses.dataclass
class Case:
    unit: str  # "ray" or "test"
    units: int
    instructions: int  # executed by kdpack's code (the harness left out)
    functions: dict  # function name (function_key) -> self instructions, harness left out
    profile: str = None  # the dump's path, when kept

    def per_unit(self, instructions=None):
        return (self.instructions if instructions is None else instructions) / self.units


def valgrind_available():
    return shutil.which("valgrind") is not None


def function_key(name):
    """A demangled name without its return type and parameter list, which tells
    instantiations apart but keeps the keys readable: the part between the last space and the
    first '(' outside template arguments, braces, operator names and GCC's vector types
    ('(anonymous namespace)' is part of the name)."""
    depth, i, start = 0, 0, 0
    while i < len(name):
        if name.startswith("(anonymous namespace)", i):
            i += len("(anonymous namespace)")
            continue
        if name.startswith("__vector(", i):  # GCC's vector types: "float __vector(8)"
            i = name.index(")", i) + 1
            continue
        if name.startswith("operator", i) and (i == 0 or not (name[i - 1].isalnum()
                                                               or name[i - 1] == "_")):
            i += len("operator")
            if name.startswith("()", i):
                i += 2
            while i < len(name) and name[i] in "+-*/%^&|~!=<>,[]":
                i += 1
            # "operator new", "operator bool", "operator< <T>": that space is not the one
            # after a return type.
            if name.startswith(" ", i):
                i += 1
            continue
        c = name[i]
        if c in "<{[":
            depth += 1
        elif c in ">}]":
            depth -= 1
        elif c == " " and depth == 0:
            start = i + 1
        elif c == "(" and depth == 0:
            return name[start:i]
        i += 1
    return name[start:]


def is_harness(function):
    """Whether a function (function_key) is the measuring code, not kdpack's."""
    return function == "main" or "kdpack::cases::" in function


def read_profile(path):
    """(region name, total Ir, {function key: self Ir}) of one callgrind dump."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    trigger = TRIGGER.search(text)
    summary = SUMMARY.search(text)
    names, functions = {}, {}
    current, after_calls = None, False
    for line in text.splitlines():
        if line.startswith(("fn=", "cfn=")):
            # Compressed names: "(id) name" the first time, "(id)" afterwards.
            m = re.match(r"c?fn=\((\d+)\)(?: (.*))?$", line)
            name = line.split("=", 1)[1]
            if m:
                if m[2] is not None:
                    names[m[1]] = m[2]
                name = names.get(m[1], name)
            if line.startswith("fn="):
                current = function_key(name)
            after_calls = False
        elif line.startswith("calls="):
            after_calls = True
        elif line[:1].isdigit() or line[:1] in "+-*":
            # A cost line "position Ir"; the one right after calls= is the call's inclusive
            # cost, not the function's own.
            fields = line.split()
            if not after_calls and current is not None and len(fields) > 1:
                functions[current] = functions.get(current, 0) + int(fields[1])
            after_calls = False
    if not trigger or not summary:
        return None
    return trigger[1], int(summary[1]), functions


def count_cases(command, isa, profiles=None):
    """{case name: Case} of `command` (a list: program and arguments) under callgrind with
    KDPACK_ISA=isa. `profiles`: a folder to keep the dumps in (emptied first), else a
    temporary one. Raises UnsupportedIsa or CountError."""
    with tempfile.TemporaryDirectory(prefix="kdpack-callgrind-") as tmp:
        folder = profiles or tmp
        if profiles:
            shutil.rmtree(profiles, ignore_errors=True)
            os.makedirs(profiles)
        out = os.path.join(folder, "callgrind.out")
        run = subprocess.run(
            ["valgrind", "--tool=callgrind", "--collect-atstart=no",
             f"--callgrind-out-file={out}", *command],
            capture_output=True, text=True, env=dict(os.environ, KDPACK_ISA=isa))
        if run.returncode == UNSUPPORTED_ISA:
            raise UnsupportedIsa(run.stderr.strip().splitlines()[-1])
        if run.returncode != 0:
            raise CountError(f"{' '.join(command)} under callgrind exited with "
                             f"{run.returncode}:\n{run.stdout}{run.stderr}")
        dumps = {}
        for name in os.listdir(folder):
            if re.fullmatch(r"callgrind\.out\.\d+", name):
                profile = read_profile(os.path.join(folder, name))
                if profile:
                    dumps[profile[0]] = (profile, os.path.join(folder, name))
        cases = {}
        for name, units, unit in CASE_LINE.findall(run.stdout):
            if name not in dumps:
                raise CountError(f"{name}: no callgrind profile (was the program built "
                                 "without valgrind/callgrind.h?)")
            (_, total, functions), path = dumps[name]
            if sum(functions.values()) != total:
                raise CountError(f"{path}: the functions' costs do not add up to its summary")
            kdpack = {f: count for f, count in functions.items() if not is_harness(f)}
            cases[name] = Case(unit, int(units), sum(kdpack.values()), kdpack,
                               path if profiles else None)
        if not cases:
            raise CountError(f"{' '.join(command)} printed no cases:\n{run.stdout}")
        return cases
