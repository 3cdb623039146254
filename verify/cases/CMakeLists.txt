# Cases: what a case is (CaseSpec, InterfaceSpec, FieldSpec), how it becomes particles and a
# set-up (neighbours, classes), the particle classes, interfaces from their descriptions.
mfv_verify_module(cases SOURCES src/case_spec.cpp src/classes.cpp src/interfaces.cpp src/setup.cpp
                  PUBLIC mfv_particles mfv_particle_files mfv_neighbors mfv_schemes mfv_geometry mfv_fields mfv_kernels mfv_core)
