# Schemes from outside and the deliberately broken ones: the registry (built-ins, canaries,
# plugins through the C ABI, C++ schemes), the subprocess protocol of external schemes, the canaries.
mfv_verify_module(schemes SOURCES src/registry.cpp src/external.cpp src/canaries.cpp src/evaluate.cpp
                  PUBLIC mfv_schemes mfv_particles mfv_core mfv_plugin_abi PRIVATE fmt::fmt ${CMAKE_DL_LIBS})
