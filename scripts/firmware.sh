#!/usr/bin/env bash
# The finite-memory observer on an STM32F405 (Cortex-M4F) under QEMU's netduinoplus2: installs
# what it needs (Debian's rustc-web, rust-web-src, cargo-web, gcc-arm-none-eabi,
# qemu-system-arm), simulates a recorded log (0.25 s at 8 kHz), builds embedded/stm32f405 with
# the log in flash (RUSTC_BOOTSTRAP=1 /usr/bin/cargo, core built from source, linked by
# arm-none-eabi-gcc with cortex-m-rt's link.x), runs it in QEMU, compares its estimates with
# the host's, and prints flash and RAM use and the instructions per update.
# Exit non-zero on a mismatch or any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
fw=$root/embedded/stm32f405
export CARGO_TARGET_DIR=$fw/target
mkdir -p "$CARGO_TARGET_DIR"

t0=$(date +%s)
need=()
command -v arm-none-eabi-gcc >/dev/null || need+=(gcc-arm-none-eabi)
command -v qemu-system-arm >/dev/null || need+=(qemu-system-arm)
[ -x /usr/bin/cargo ] || need+=(cargo-web)
[ -x /usr/bin/rustc ] || need+=(rustc-web)
[ -d /usr/lib/rustlib/src/rust/library/core ] || need+=(rust-web-src)
if [ ${#need[@]} -gt 0 ]; then
  echo "== apt-get install ${need[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
t1=$(date +%s)
echo "install: $((t1 - t0)) s"

echo "== the recorded log (host): 0.25 s at 8 kHz, stamps with 2 % jitter"
# The host's tools build with the workspace's own toolchain into the workspace's target.
CARGO_TARGET_DIR=$root/target cargo build --release -q -p algobs-c --example simulate_log
sim=$root/target/release/examples/simulate_log
"$sim" bin "$fw/target/log.bin" --rate 8000 --seconds 0.25 --jitter 0.02
export ALGOBS_FW_LOG=$fw/target/log.bin

echo "== build: thumbv7em-none-eabihf (Debian's rustc $(/usr/bin/rustc --version | cut -d' ' -f2), build-std core)"
t2=$(date +%s)
(cd "$fw" && RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc \
  /usr/bin/cargo build --release -q)
elf=$fw/target/thumbv7em-none-eabihf/release/algobs-stm32f405
t3=$(date +%s)
echo "firmware build: $((t3 - t2)) s"

echo "== run: qemu-system-arm -M netduinoplus2 -icount shift=0"
out=$fw/target/out.txt
timeout 300 qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" > "$out"
t4=$(date +%s)
echo "QEMU: $((t4 - t3)) s, $(grep -c '^E ' "$out") estimates"

echo "== compare with the host"
"$sim" check-firmware "$fw/target/log.bin" "$out" --window 0.05

echo "== footprint (arm-none-eabi-size)"
arm-none-eabi-size "$elf"
log_bytes=$(stat -c %s "$fw/target/log.bin")
read -r text data bss _ < <(arm-none-eabi-size "$elf" | tail -1)
stack=$(awk '$1 == "S" { print $2 }' "$out")
echo "flash: $((text + data)) bytes, of which the recorded log $log_bytes: program $((text + data - log_bytes)) bytes"
echo "RAM: $((data + bss)) bytes static (the ring: $(( (2 * 401 + 8) * 72 )) bytes, 810 slots of 72) + $stack bytes of stack at most"

echo "== instructions per update (SysTick under -icount, calibrated on 2e6 loop instructions)"
awk '$1 == "T" {
  n = $2; total = $3; worst = $4; over = $5; per = $6 / $7
  printf "%d updates: %.0f instructions per update on average, %.0f at most (%.4f SysTick ticks per instruction)\n", n, (total - n * over) / n / per, (worst - over) / per, per
}' "$out"
echo "firmware: $(( $(date +%s) - t0 )) s in all"
