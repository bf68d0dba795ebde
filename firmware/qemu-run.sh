#!/usr/bin/env bash
# Cargo runner: boots the ELF in QEMU (machine from FTIC_QEMU_MACHINE, default mps2-an386) with
# semihosting, decodes defmt with defmt-print, and exits with the firmware's exit code.
set -uo pipefail
elf="$1"
machine="${FTIC_QEMU_MACHINE:-mps2-an386}"
cpu=cortex-m4
# FTIC_QEMU_ICOUNT=1 adds -icount shift=0: one instruction = 1 ns of virtual time, so the cost figures the firmware logs
# are instruction counts (the run is then deterministic but slow: ~2 min). Off by default.
icount=()
[ "${FTIC_QEMU_ICOUNT:-0}" = 1 ] && icount=(-icount shift=0,sleep=off)
timeout "${FTIC_QEMU_TIMEOUT:-60}" qemu-system-arm -machine "$machine" -cpu "$cpu" "${icount[@]}" -display none -monitor none -serial none \
  -semihosting-config enable=on,target=native -kernel "$elf" | defmt-print -e "$elf"
exit "${PIPESTATUS[0]}"
