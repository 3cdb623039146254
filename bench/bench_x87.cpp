// What x87 long double memory traffic costs on this machine (docs/performance.md, "Why the long
// double loops are slow"): the batch and packed long double cspm loops keep their seven sums in
// memory (x87's eight registers hold no seven sums plus temporaries), so per neighbour they load
// and store 80-bit values some 26 times. Also what the arithmetic itself allows: x87 multiplies
// in registers, loads beside them, square roots (the ceiling of the long double cspm in
// docs/performance.md). Each benchmark repeats a fixed
// instruction sequence in inline assembly (x86-64 only); the time per iteration is the figure.
#include <benchmark/benchmark.h>

#if defined(__x86_64__)

namespace {

alignas(16) long double slot[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
alignas(16) double dslot[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};

/// Four independent 80-bit loads (fldt), popped again: load throughput.
void four_fldt(benchmark::State& state) {
  for (auto _ : state)
    asm volatile(
        "fldt %0\n\tfldt %1\n\tfldt %2\n\tfldt %3\n\t"
        "fstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\t"
        :
        : "m"(slot[0]), "m"(slot[1]), "m"(slot[2]), "m"(slot[3])
        : "memory");
}
BENCHMARK(four_fldt);

/// Two independent 80-bit load + store pairs (fldt, fstpt to another slot).
void two_fldt_fstpt(benchmark::State& state) {
  for (auto _ : state)
    asm volatile("fldt %0\n\tfstpt %1\n\tfldt %2\n\tfstpt %3\n\t"
                 :
                 : "m"(slot[4]), "m"(slot[5]), "m"(slot[6]), "m"(slot[7])
                 : "memory");
}
BENCHMARK(two_fldt_fstpt);

/// A sum kept in memory, as GCC keeps the loops' sums: load it, add a loaded term, store it back
/// (each iteration waits for the previous store): 80-bit slots.
void sum_in_memory_m80(benchmark::State& state) {
  for (auto _ : state)
    asm volatile("fldt %0\n\tfldt %1\n\tfaddp\n\tfstpt %1\n\t" : : "m"(slot[8]), "m"(slot[9]) : "memory");
}
BENCHMARK(sum_in_memory_m80);

/// The same with 64-bit slots (fldl / fstpl): the store-to-load chain, not the 80-bit format.
void sum_in_memory_m64(benchmark::State& state) {
  for (auto _ : state)
    asm volatile("fldl %0\n\tfldl %1\n\tfaddp\n\tfstpl %1\n\t" : : "m"(dslot[8]), "m"(dslot[9]) : "memory");
}
BENCHMARK(sum_in_memory_m64);

/// Four sums in registers, one add each per step (the rate the loops would have if their sums
/// fitted), 16 steps per iteration inside one assembly block (the x87 stack is left as found).
void four_sums_in_registers_16_steps(benchmark::State& state) {
  for (auto _ : state)
    asm volatile(
        "fldz\n\tfldz\n\tfldz\n\tfldz\n\tfld1\n\t"
        ".rept 16\n\tfadd %%st(0), %%st(1)\n\tfadd %%st(0), %%st(2)\n\tfadd %%st(0), %%st(3)\n\t"
        "fadd %%st(0), %%st(4)\n\t.endr\n\t"
        "fstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\t" ::
            : "memory");
}
BENCHMARK(four_sums_in_registers_16_steps);

/// Seven independent products in registers (x87's eight, the factor 1 in st(0)), 16 steps per
/// iteration: the throughput of x87 arithmetic with every operand in a register, 112 multiplies
/// per iteration (docs/performance.md has the figures).
void seven_products_in_registers_16_steps(benchmark::State& state) {
  for (auto _ : state)
    asm volatile(
        "fld1\n\tfld1\n\tfld1\n\tfld1\n\tfld1\n\tfld1\n\tfld1\n\tfld1\n\t"
        ".rept 16\n\tfmul %%st(0), %%st(1)\n\tfmul %%st(0), %%st(2)\n\tfmul %%st(0), %%st(3)\n\t"
        "fmul %%st(0), %%st(4)\n\tfmul %%st(0), %%st(5)\n\tfmul %%st(0), %%st(6)\n\tfmul %%st(0), %%st(7)\n\t.endr\n\t"
        "fstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\t"
        "fstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\t" ::
            : "memory");
}
BENCHMARK(seven_products_in_registers_16_steps);

/// 16 steps of five products (80 multiplies) and, in each step, two 80-bit loads added into a
/// sixth register (32 loads, 32 adds): whether loads and arithmetic overlap. Without overlap this
/// would take the 112 operations' time (seven_products_in_registers_16_steps) plus 32 loads'
/// (four_fldt); where they overlap it takes about the larger of the two.
void five_products_two_fldt_16_steps(benchmark::State& state) {
  for (auto _ : state)
    asm volatile(
        "fldz\n\tfld1\n\tfld1\n\tfld1\n\tfld1\n\tfld1\n\tfld1\n\t"
        ".rept 16\n\tfmul %%st(0), %%st(1)\n\tfmul %%st(0), %%st(2)\n\tfmul %%st(0), %%st(3)\n\t"
        "fmul %%st(0), %%st(4)\n\tfmul %%st(0), %%st(5)\n\t"
        "fldt %0\n\tfaddp %%st(0), %%st(7)\n\tfldt %1\n\tfaddp %%st(0), %%st(7)\n\t.endr\n\t"
        "fstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\t"
        "fstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\t"
        :
        : "m"(slot[10]), "m"(slot[11])
        : "memory");
}
BENCHMARK(five_products_two_fldt_16_steps);

/// Four square roots per step on four independent registers (fsqrt works on st(0); fxch brings
/// the next one there), 64 per iteration, of values equal to 1: the x87 square root's cost when
/// four can be in flight (four chains cannot tell its latency from its throughput).
void four_fsqrt_16_steps(benchmark::State& state) {
  for (auto _ : state)
    asm volatile(
        "fld1\n\tfld1\n\tfld1\n\tfld1\n\t"
        ".rept 16\n\tfsqrt\n\tfxch %%st(1)\n\tfsqrt\n\tfxch %%st(2)\n\tfsqrt\n\tfxch %%st(3)\n\tfsqrt\n\t.endr\n\t"
        "fstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\tfstp %%st(0)\n\t" ::
            : "memory");
}
BENCHMARK(four_fsqrt_16_steps);

}  // namespace

#endif

BENCHMARK_MAIN();
