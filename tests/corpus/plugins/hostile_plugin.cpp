// Hostile plugins for the bad-input corpus (tests/corpus/cases.txt): one source, one variant per
// HOSTILE_* definition. Each is a well-formed shared library that breaks one rule of the C ABI
// (lib/schemes/include/mfv/schemes/plugin.h); mfverify must refuse it with a clear message. One,
// ONLY_1D, is valid but offers 1D only: asked for another dimension, mfverify must say so.
#include <mfv/schemes/plugin.h>

#include <cmath>
#include <cstring>
#include <limits>

/* Shepard's value, correct unless a variant breaks it. */
extern "C" {

static int evaluate(void* user, const mfv_stencil_v1* s, long double* out, long double* cond, char* message,
                    size_t message_size) {
  (void)user;
  long double num = 0, den = 0;
  for (long k = 0; k < s->n; ++k) {
    const long double w = s->volume[k] * s->kernel[k * s->n_kernel_terms];
    num += w * s->f[k];
    den += w;
  }
  *cond = 1;
#if defined(HOSTILE_NAN_VALUE)
  (void)message;
  (void)message_size;
  out[0] = std::numeric_limits<long double>::quiet_NaN();
  return MFV_STATUS_OK;
#elif defined(HOSTILE_INF_VALUE)
  (void)message;
  (void)message_size;
  out[0] = num / den;
  if (s->particle == 3) out[0] = std::numeric_limits<long double>::infinity();
  return MFV_STATUS_OK;
#elif defined(HOSTILE_BAD_STATUS)
  (void)message;
  (void)message_size;
  out[0] = num / den;
  return 42;
#elif defined(HOSTILE_ERROR_STATUS)
  out[0] = 0;
  std::strncpy(message, "licence server unreachable", message_size - 1);
  return MFV_STATUS_ERROR;
#else
  (void)message;
  (void)message_size;
  out[0] = num / den;
  return MFV_STATUS_OK;
#endif
}

static const mfv_scheme_v1 schemes[] = {{
#if defined(HOSTILE_BUILTIN_NAME)
    "cspm",
#else
    "hostile",
#endif
#if defined(HOSTILE_BAD_DIMENSIONS)
    8u,
#elif defined(HOSTILE_ONLY_1D)
    1u,
#else
    7u,
#endif
    0, {0, 0, 0, 0}, 0, 0, 0,
#if defined(HOSTILE_BAD_EPSILON)
    0.5,
#else
    2.220446049250313e-16,
#endif
    nullptr, nullptr, evaluate}};

static const mfv_plugin_v1 table = {
#if defined(HOSTILE_ABI_VERSION)
    99,
#else
    MFV_PLUGIN_ABI_VERSION,
#endif
    "hostile", 1, schemes};

// Version 2 tables: an operator that is not one (V2_BAD_OPERATOR), and no derivatives and no
// operator either (V2_NO_OUTPUTS).
#if defined(HOSTILE_V2_BAD_OPERATOR) || defined(HOSTILE_V2_NO_OUTPUTS)
static const char* const operators[] = {"laplace"};
static const int operator_claims[] = {0};
static mfv_scheme_v2 v2_scheme() {
  mfv_scheme_v2 s{};
  s.v1 = schemes[0];
#if defined(HOSTILE_V2_BAD_OPERATOR)
  s.n_operators = 1;
  s.operators = operators;
  s.operator_claims = operator_claims;
#else
  s.v1.derivative_order = -1;
#endif
  return s;
}
static const mfv_scheme_v2 schemes_v2[] = {v2_scheme()};
static const mfv_plugin_v2 table_v2 = {MFV_PLUGIN_ABI_VERSION_2, "hostile", 1, schemes_v2};
const mfv_plugin_v1* mfv_plugin_entry(void) { return reinterpret_cast<const mfv_plugin_v1*>(&table_v2); }
#elif defined(HOSTILE_NO_ENTRY)
const mfv_plugin_v1* not_the_entry(void) { return &table; }
#elif defined(HOSTILE_NULL_TABLE)
const mfv_plugin_v1* mfv_plugin_entry(void) { return nullptr; }
#else
const mfv_plugin_v1* mfv_plugin_entry(void) { return &table; }
#endif

}  // extern "C"
