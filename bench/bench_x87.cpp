// What x87 long double memory traffic costs on this machine (docs/performance.md, "Why the long
// double loops are slow"): the batch and packed long double cspm loops keep their seven sums in
// memory (x87's eight registers hold no seven sums plus temporaries), so per neighbour they load
// and store 80-bit values some 26 times. Each benchmark repeats a fixed instruction sequence in
// inline assembly (x86-64 only); the time per iteration is the figure.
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

}  // namespace

#endif

BENCHMARK_MAIN();
