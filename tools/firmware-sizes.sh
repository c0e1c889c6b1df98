#!/usr/bin/env bash
# Size report of the solver packages on a Cortex-M4F: for N = 10, 20, 40, 80 (and the horizon
# loop form, when rmpc-codegen has --loop) generates the default arm's package, cross-compiles it
# with arm-none-eabi-gcc -Os (-ffunction-sections -fdata-sections) and prints, as Markdown, the
# package's .text and .data (arm-none-eabi-size; .text includes .rodata, as for the Berkeley
# format) with its work array (the largest SZ_W x sizeof(real_t), one array shared by all
# functions), then .text and work bytes per function.
#   tools/firmware-sizes.sh [--build DIR] [--real double|float] [--opt -Os]
# DIR is the build directory holding runtime/codegen_tool/rmpc-codegen (default: build/fw, else
# build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="" real=double opt=-Os
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --real) real=$2; shift 2 ;;
    --opt) opt=$2; shift 2 ;;
    *) echo "usage: $0 [--build DIR] [--real double|float] [--opt -Os]" >&2; exit 2 ;;
  esac
done
if [[ -z $build ]]; then
  for d in "$root/build/fw" "$root/build"; do
    [[ -x $d/runtime/codegen_tool/rmpc-codegen ]] && build=$d && break
  done
fi
gen=${build:+$build/runtime/codegen_tool/rmpc-codegen}
[[ -n $gen && -x $gen ]] || { echo "firmware-sizes: no rmpc-codegen; build first (cmake --build build/fw)" >&2; exit 1; }
for t in arm-none-eabi-gcc arm-none-eabi-size; do
  command -v $t >/dev/null || { echo "firmware-sizes: $t not found; run tools/install-deps.sh" >&2; exit 1; }
done
case $real in double) bytes=8 ;; float) bytes=4 ;; *) echo "--real double|float" >&2; exit 2 ;; esac

cpu="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
forms=(straight)
"$gen" --help | grep -q -- '--loop' && forms+=(loop)
functions=(f grad_f g jac_g hess_l w0 loop_stage_f loop_stage_grad_f loop_stage_g loop_stage_jac_g
  loop_stage_hess_l)
declare -A text work
echo "Default arm, paper-rmpc, $real, arm-none-eabi-gcc $opt $cpu ($(arm-none-eabi-gcc -dumpversion))."
echo
echo "| N | form | .text (B) | of which .rodata (B) | .data (B) | work array (B) |"
echo "|---:|:---|---:|---:|---:|---:|"
for n in 10 20 40 80; do
  for form in "${forms[@]}"; do
    name=arm_n$n
    flags=(--config "$root/examples/arms/default-arm.toml" --horizon "$n" --name "$name" --real "$real" --out "$tmp/$form$n")
    [[ $form == loop ]] && flags+=(--loop)
    "$gen" "${flags[@]}" >/dev/null
    obj=$tmp/$form$n/$name.o
    arm-none-eabi-gcc $cpu "$opt" -std=c99 -Wall -Wextra -Wpedantic -Werror -ffunction-sections \
      -fdata-sections -c "$tmp/$form$n/$name.c" -o "$obj"
    read -r t d _ < <(arm-none-eabi-size "$obj" | tail -1)
    ro=$(arm-none-eabi-size -A "$obj" | awk '$1 ~ /^\.rodata/ {s += $2} END {print s + 0}')
    maxw=0
    for fn in "${functions[@]}"; do
      up=$(echo "${name}_$fn" | tr a-z A-Z)
      sz=$(awk -v m="#define ${up}_SZ_W" 'index($0, m" ") == 1 {print $3}' "$tmp/$form$n/$name.h")
      if [[ -z $sz ]]; then
        work[$form$n$fn]=-
        text[$form$n$fn]=-
        continue
      fi
      work[$form$n$fn]=$((sz * bytes))
      ((sz > maxw)) && maxw=$sz
      text[$form$n$fn]=$(arm-none-eabi-size -A "$obj" | awk -v s=".text.${name}_$fn" '$1 == s {print $2}')
    done
    echo "| $n | $form | $t | $ro | $d | $((maxw * bytes)) |"
  done
done
echo
echo "Per function: .text / work array, bytes (the accessors such as _work_size and _sparsity_in,"
echo "the sparsity patterns, the bounds and the loop's scatter tables are in the package's total only)."
echo
for form in "${forms[@]}"; do
  echo "| function ($form) | N = 10 | N = 20 | N = 40 | N = 80 |"
  echo "|:---|---:|---:|---:|---:|"
  for fn in "${functions[@]}"; do
    [[ ${text[${form}10$fn]} == - ]] && continue
    row="| $fn"
    for n in 10 20 40 80; do row+=" | ${text[$form$n$fn]} / ${work[$form$n$fn]}"; done
    echo "$row |"
  done
  echo
done
((${#forms[@]} > 1)) || echo "(No horizon loop form: this rmpc-codegen has no --loop.)"
