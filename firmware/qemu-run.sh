#!/usr/bin/env bash
# Cargo runner: boots the ELF in QEMU (machine from FTIC_QEMU_MACHINE, default mps2-an386) with
# semihosting, decodes defmt with defmt-print, and exits with the firmware's exit code.
set -uo pipefail
elf="$1"
machine="${FTIC_QEMU_MACHINE:-mps2-an386}"
cpu=cortex-m4
timeout "${FTIC_QEMU_TIMEOUT:-60}" qemu-system-arm -machine "$machine" -cpu "$cpu" -display none -monitor none -serial none \
  -semihosting-config enable=on,target=native -kernel "$elf" | defmt-print -e "$elf"
exit "${PIPESTATUS[0]}"
