#!/usr/bin/env bash
# The finite-memory observer on an STM32F405 (Cortex-M4F) under QEMU's netduinoplus2: installs
# what it needs (Debian's rustc-web, rust-web-src, cargo-web, gcc-arm-none-eabi,
# qemu-system-arm), simulates a recorded log (0.25 s at 8 kHz), builds embedded/stm32f405 with
# the log in flash (RUSTC_BOOTSTRAP=1 /usr/bin/cargo, core built from source, linked by
# arm-none-eabi-gcc with cortex-m-rt's link.x), runs it in QEMU, compares its estimates with
# the host's, and prints flash and RAM use and the instructions per update: first the f32
# observer (the FPU's precision, the firmware's default), then the f64 one (software double,
# feature f64) for comparison; then the C API on the target: libalgobs_c.a built for
# thumbv7em-none-eabihf and linked by gcc into a bare-metal C program (examples/c/firmware)
# that runs the f32 functions on the same log.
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

echo "== the recorded logs (host): 0.25 s at 8 kHz, stamps with 2 % jitter"
# The host's tools build with the workspace's own toolchain into the workspace's target.
CARGO_TARGET_DIR=$root/target cargo build --release -q -p algobs-c --example simulate_log
sim=$root/target/release/examples/simulate_log
# f32: steps, increments of an 8192-count encoder, inputs; f64: times, positions, inputs.
"$sim" bin32 "$fw/target/log32.bin" --rate 8000 --seconds 0.25 --jitter 0.02 --counts 8192
"$sim" bin "$fw/target/log64.bin" --rate 8000 --seconds 0.25 --jitter 0.02
elf=$fw/target/thumbv7em-none-eabihf/release/algobs-stm32f405
build_s=0

# run VARIANT: build with the log in flash, run in QEMU, compare, report.
run() {
  local v=$1 features=() check=check-firmware32
  if [ "$v" = f64 ]; then features=(--features f64); check=check-firmware; fi
  local log=$fw/target/log${v#f}.bin out=$fw/target/out-$v.txt
  echo "== $v: build for thumbv7em-none-eabihf (Debian's rustc $(/usr/bin/rustc --version | cut -d' ' -f2), build-std core)"
  local b0; b0=$(date +%s)
  (cd "$fw" && ALGOBS_FW_LOG=$log RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc \
    /usr/bin/cargo build --release -q -Z build-std=core "${features[@]}")
  local b1; b1=$(date +%s)
  build_s=$((build_s + b1 - b0))
  echo "$v: firmware build $((b1 - b0)) s"
  timeout 300 qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" > "$out"
  echo "$v: QEMU $(( $(date +%s) - b1 )) s, $(grep -c '^E ' "$out") estimates"
  "$sim" "$check" "$log" "$out" --window 0.05
  arm-none-eabi-size "$elf"
  local text data bss stack log_bytes
  read -r text data bss _ < <(arm-none-eabi-size "$elf" | tail -1)
  log_bytes=$(stat -c %s "$log")
  stack=$(awk '$1 == "S" { print $2 }' "$out")
  echo "$v: flash $((text + data)) bytes = program $((text + data - log_bytes)) + the recorded log $log_bytes"
  echo "$v: RAM $((data + bss + stack)) bytes = $((data + bss)) static (the observer's ring) + $stack of stack at most"
  awk -v v="$v" '$1 == "T" {
    n = $2; total = $3; worst = $4; over = $5; per = $6 / $7
    printf "%s: %.0f instructions per update on average, %.0f at most, over %d updates (SysTick under -icount: %.4f ticks per instruction, calibrated on 2e6 loop instructions)\n", v, (total - n * over) / n / per, (worst - over) / per, n, per
  }' "$out"
}

run f32
run f64

echo "== C on the target: libalgobs_c.a for thumbv7em-none-eabihf (no_std), examples/c/firmware with gcc alone"
b0=$(date +%s)
RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc CARGO_TARGET_DIR=$fw/target/c-lib \
  /usr/bin/cargo build --release -q -p algobs-c --lib --no-default-features --features panic-handler \
  --target thumbv7em-none-eabihf -Z build-std=core
lib=$fw/target/c-lib/thumbv7em-none-eabihf/release/libalgobs_c.a
celf=$fw/target/c-firmware.elf
arm-none-eabi-gcc -std=c11 -O2 -Wall -Wextra -Werror -mcpu=cortex-m4 -mthumb -mfloat-abi=hard \
  -mfpu=fpv4-sp-d16 -ffunction-sections -fdata-sections -nostdlib -nostartfiles \
  -T examples/c/firmware/link.ld -Wl,--gc-sections -Wl,--no-warn-execstack \
  -Icrates/algobs-c/include -DLOG_FILE="\"$fw/target/log32.bin\"" \
  examples/c/firmware/main.c examples/c/firmware/log.S "$lib" -o "$celf"
b1=$(date +%s)
build_s=$((build_s + b1 - b0))
echo "C: library and program build $((b1 - b0)) s"
out=$fw/target/out-c.txt
timeout 300 qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$celf" > "$out"
echo "C: QEMU $(( $(date +%s) - b1 )) s, $(grep -c '^E ' "$out") estimates"
"$sim" check-firmware32 "$fw/target/log32.bin" "$out" --window 0.05
arm-none-eabi-size "$celf"
read -r text data bss _ < <(arm-none-eabi-size "$celf" | tail -1)
echo "C: flash $((text + data)) bytes = program $((text + data - $(stat -c %s "$fw/target/log32.bin"))) + the recorded log; RAM $((data + bss)) bytes static (the state: $((512 + 24 * 411)), the output buffer 2048)"
awk '$1 == "T" {
  n = $2; total = $3; worst = $4; over = $5; per = $6 / $7
  printf "C: %.0f instructions per algobs_fm32_update on average, %.0f at most, over %d updates\n", (total - n * over) / n / per, (worst - over) / per, n
}' "$out"
echo "firmware builds: $build_s s; firmware.sh: $(( $(date +%s) - t0 )) s in all"
