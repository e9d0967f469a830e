#!/usr/bin/env python3
"""Reads the samples of libkdpack-time-sampler.so (benchmarks/time_sampler/time_sampler.cpp).

  time_profile.py functions BINARY SAMPLES [--top N]
      share of the samples per function of BINARY
  time_profile.py diff BINARY_A SAMPLES_A BINARY_B SAMPLES_B [--top N]
      samples per function in two runs of the same work (e.g. two compilers' builds), largest
      differences first; function names are compared demangled
  time_profile.py listing BINARY SAMPLES NAME
      the disassembly of the sampled function whose demangled name contains NAME (the one
      with the most samples), each instruction with its share of the function's samples

Needs binutils (nm, c++filt, objdump). Samples outside the executable's functions (shared libraries)
are counted as one line.
"""
import argparse
import bisect
import collections
import re
import subprocess
import sys


def functions_of(binary):
    """[(start, end, mangled, demangled)] of the sized text symbols of `binary`, by address."""
    out = subprocess.run(['nm', '--defined-only', '-S', binary], capture_output=True, text=True,
                         check=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split(' ', 3)
        if len(parts) == 4 and parts[2] in 'tTwW':
            start = int(parts[0], 16)
            rows.append((start, start + int(parts[1], 16), parts[3]))
    rows.sort()
    # One c++filt over the same list keeps each demangled name with its own symbol (two
    # separate nm runs would pair aliases at one address in different orders).
    demangled = subprocess.run(['c++filt'], input='\n'.join(r[2] for r in rows),
                               capture_output=True, text=True, check=True).stdout.splitlines()
    return [(a, e, m, d) for (a, e, m), d in zip(rows, demangled)]


def read_samples(path):
    with open(path) as f:
        for line in f:
            address, count = line.split()
            yield int(address, 16), int(count)


def per_function(binary, samples):
    """Counter demangled name -> samples, and mangled name of each demangled name."""
    funcs = functions_of(binary)
    starts = [f[0] for f in funcs]
    counts, mangled = collections.Counter(), {}
    for address, count in read_samples(samples):
        i = bisect.bisect_right(starts, address) - 1
        if i < 0 or address >= funcs[i][1]:
            counts[OUTSIDE] += count
            continue
        counts[funcs[i][3]] += count
        mangled[funcs[i][3]] = funcs[i][2]
    return counts, mangled


# Samples in shared libraries (libc, TBB, the loader) or outside any sized function.
OUTSIDE = '(outside the executable\'s functions)'


def short(name, width=140):
    return name if len(name) <= width else name[:width - 3] + '...'


def cmd_functions(a):
    counts, _ = per_function(a.binary, a.samples)
    total = sum(counts.values())
    print(f'{total} samples')
    for name, count in counts.most_common(a.top):
        print(f'{100.0 * count / total:6.2f} % {count:8d}  {short(name)}')


def without_clones(counts):
    """Counts by name with the compiler's clone suffixes (" [clone .isra.0]") removed, so that
    two compilers' builds of the same function compare."""
    merged = collections.Counter()
    for name, count in counts.items():
        merged[re.sub(r' \[clone [^\]]*\]', '', name)] += count
    return merged


def cmd_diff(a):
    ca = without_clones(per_function(a.binary_a, a.samples_a)[0])
    cb = without_clones(per_function(a.binary_b, a.samples_b)[0])
    print(f'{sum(ca.values())} samples in A, {sum(cb.values())} in B')
    names = sorted(set(ca) | set(cb), key=lambda n: -abs(cb[n] - ca[n]))
    print(f'{"A":>8} {"B":>8} {"B - A":>8}  function')
    for name in names[:a.top]:
        print(f'{ca[name]:8d} {cb[name]:8d} {cb[name] - ca[name]:+8d}  {short(name)}')


def cmd_listing(a):
    counts, mangled = per_function(a.binary, a.samples)
    matches = [n for n in counts if a.name in n and n != OUTSIDE]
    if not matches:
        sys.exit(f'no sampled function contains "{a.name}"')
    name = max(matches, key=lambda n: counts[n])
    out = subprocess.run(['objdump', '-d', '--no-show-raw-insn', '-M', 'intel',
                          '--disassemble=' + mangled[name], a.binary],
                         capture_output=True, text=True, check=True).stdout
    instructions = []
    for line in out.splitlines():
        m = re.match(r'^\s*([0-9a-f]+):\s+(.*)$', line)
        if m:
            instructions.append((int(m.group(1), 16), m.group(2)))
    by_address = collections.Counter()
    first, last = instructions[0][0], instructions[-1][0]
    for address, count in read_samples(a.samples):
        if first <= address <= last:
            by_address[address] += count
    total = sum(by_address.values())
    print(f'{short(name)}: {total} samples')
    for address, text in instructions:
        share = 100.0 * by_address[address] / total if total else 0.0
        print(f'{address:8x} {share:5.1f} %  {text[:72]:72s} {"#" * int(share)}')


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    sub = p.add_subparsers(dest='command', required=True)
    f = sub.add_parser('functions')
    f.add_argument('binary')
    f.add_argument('samples')
    f.add_argument('--top', type=int, default=25)
    f.set_defaults(run=cmd_functions)
    d = sub.add_parser('diff')
    for arg in ('binary_a', 'samples_a', 'binary_b', 'samples_b'):
        d.add_argument(arg)
    d.add_argument('--top', type=int, default=25)
    d.set_defaults(run=cmd_diff)
    lst = sub.add_parser('listing')
    lst.add_argument('binary')
    lst.add_argument('samples')
    lst.add_argument('name')
    lst.set_defaults(run=cmd_listing)
    a = p.parse_args()
    a.run(a)


if __name__ == '__main__':
    main()
