#!/usr/bin/env bash
# The CPU a speed figure belongs to, in one line for the JSON results: the model name and,
# since VMs often report a generic one ("AMD EPYC"), family, model and the widest vector ISA.
set -euo pipefail
name=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')
family=$(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | tr -d ' ')
model=$(grep -m1 '^model[[:space:]]*:' /proc/cpuinfo | cut -d: -f2 | tr -d ' ')
if grep -qw avx512f /proc/cpuinfo; then isa=AVX-512; elif grep -qw avx2 /proc/cpuinfo; then isa="AVX2 + FMA"; else isa="no AVX2"; fi
echo "$name (family $family, model $model, $isa, $(nproc) cores)"
