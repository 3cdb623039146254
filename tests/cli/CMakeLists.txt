# Command-line tests: exit codes, messages and files of mfverify (docs/design.md, "Contracts").
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${work})
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)

# mfv_cli_case(<name> EXIT <code> ARGS <arg>... [STDOUT re] [STDERR re] [CREATES f] [NO_FILE f]
#              [DEPENDS test])
function(mfv_cli_case name)
  cmake_parse_arguments(C "" "EXIT;STDOUT;STDERR;CREATES;NO_FILE;DEPENDS" "ARGS" ${ARGN})
  list(JOIN C_ARGS "|" joined)
  set(defs -DARGS=$<TARGET_FILE:mfverify>|${joined} -DEXIT=${C_EXIT} -DWORKDIR=${work})
  foreach(opt STDOUT STDERR CREATES NO_FILE)
    if(DEFINED C_${opt})
      list(APPEND defs "-D${opt}=${C_${opt}}")
    endif()
  endforeach()
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS "quick;cli")
  if(DEFINED C_DEPENDS)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_REQUIRED ${C_DEPENDS})
  endif()
endfunction()

# --- the kernels for outside authors
mfv_cli_case(kernels EXIT 0 ARGS kernels STDOUT "wendland-c4 +2h +C4 +0.75 ")
mfv_cli_case(kernels_table EXIT 0 ARGS kernels --table --kernel cubic --dim 1 STDOUT "cubic 1D: alpha_d = 1 \\(W\\(0\\) = 0.6666666666666666667\\)\n +q +W +dW/dr\n +0 +0.6666666666666666667 +0\n")
mfv_cli_case(kernels_unknown EXIT 2 ARGS kernels --kernel gauss STDERR "unknown kernel 'gauss'")
mfv_cli_case(kernels_bad_dim EXIT 2 ARGS kernels --table --dim 4 STDERR "option --dim: expected 1, 2 or 3, got 4")

# --- help and version
mfv_cli_case(help EXIT 0 ARGS --help STDOUT "Exit codes: 0 all checks passed, 1 a check failed, 2 bad usage")
mfv_cli_case(eval_help EXIT 0 ARGS eval --help STDOUT "Output CSV: index \\(0-based input row\\)")
mfv_cli_case(no_command EXIT 2 ARGS STDERR "A subcommand is required")
mfv_cli_case(unknown_command EXIT 2 ARGS frobnicate STDERR "mfverify: error:")

# --- the seed's Table 1 layout and the must-show evaluation
mfv_cli_case(generate_table1 EXIT 0 ARGS generate seed-fig4 --out table1.csv CREATES ${work}/table1.csv)
set_tests_properties(cli_generate_table1 PROPERTIES FIXTURES_SETUP table1)
mfv_cli_case(eval_rdsph2_table1 EXIT 0 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 1.5 --targets 10
             STDOUT "^index,value,d_x,d_xx,n_neighbors,n_same_side,cond,status\n10,231,32(\\.00000000000000000[0-9]*)?,[0-9.]+,5,3,163\\.778,ok\n$")
mfv_cli_case(eval_rdsph2_digits EXIT 0 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph --order 2 --kernel cubic --h 1.5 --targets 10 --digits 15
             STDOUT "\n10,231,32,2,5,3,163\\.778,ok\n")
mfv_cli_case(eval_dsph_table1 EXIT 0 DEPENDS table1
             ARGS eval --particles table1.csv --scheme dsph --kernel cubic --h 1.5 --targets 10 --digits 7
             STDOUT "\n10,241\\.3443,32\\.7,5,3,1,ok\n")
mfv_cli_case(eval_rdsph1_table1 EXIT 0 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph1 --kernel cubic --h 1.5 --targets 10 --digits 7
             STDOUT "\n10,230\\.875,33\\.5,5,3,6\\.11111,ok\n")
mfv_cli_case(eval_double EXIT 0 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 1.5 --targets 10 --precision double --digits 12
             STDOUT "\n10,231,32,2,5,3,163\\.778,ok\n")
mfv_cli_case(eval_out_file EXIT 0 DEPENDS table1
             ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h 1.5 --out cspm.csv CREATES ${work}/cspm.csv)
mfv_cli_case(seed_tables EXIT 0 ARGS seed-tables STDOUT "78 of 78 printed cells reproduced at the printed precision")

# --- operators (docs/mathematics.md, "Operators") on a lattice jittered by 15 % of dx: quadratic
# fields with lap f = 4, div (u, v) = 2 and curl (u, v) = -2 everywhere; 3D: curl (y, z, x) = (-1, -1, -1).
mfv_cli_case(generate_vector2d EXIT 0
             ARGS generate lattice --dim 2 --count 13 --dx 0.1 --perturb 0.015 --field x^2+3*x*y+y^2
                  --component u=x^2+3*y+2*x-y^2 --component v=-2*x*y+x --out vector2d.csv CREATES ${work}/vector2d.csv)
set_tests_properties(cli_generate_vector2d PROPERTIES FIXTURES_SETUP vector2d)
mfv_cli_case(eval_laplacian_fatehi_manzari EXIT 0 DEPENDS vector2d
             ARGS eval --particles vector2d.csv --scheme fatehi-manzari --operator laplacian --kernel wendland-c4 --h 0.13 --targets 84 --digits 15
             STDOUT "^index,lap,n_neighbors,n_same_side,cond,status\n84,4,21,21,[0-9.]+,ok\n$")
mfv_cli_case(eval_laplacian_trace EXIT 0 DEPENDS vector2d
             ARGS eval --particles vector2d.csv --scheme rsph2 --operator laplacian --kernel wendland-c4 --h 0.13 --targets 84,0 --digits 15
             STDOUT "\n84,4,21,21,[0-9.]+,ok\n0,4,[0-9]+,[0-9]+,[0-9.]+,ok\n$")
# Brookshaw is not exact for this quadratic on jittered particles: not 4 even at 3 digits.
mfv_cli_case(eval_laplacian_brookshaw EXIT 0 DEPENDS vector2d
             ARGS eval --particles vector2d.csv --scheme brookshaw --operator laplacian --kernel wendland-c4 --h 0.13 --targets 84 --digits 3
             STDOUT "\n84,([^4,]|4[^,])[^,]*,21,21,")
mfv_cli_case(eval_divergence EXIT 0 DEPENDS vector2d
             ARGS eval --particles vector2d.csv --scheme rsph2 --operator divergence --field u,v --kernel wendland-c4 --h 0.13 --targets 84 --digits 15
             STDOUT "^index,div,n_neighbors,n_same_side,cond,status\n84,2,21,21,")
mfv_cli_case(eval_curl EXIT 0 DEPENDS vector2d
             ARGS eval --particles vector2d.csv --scheme rsph2 --operator curl --field u,v --kernel wendland-c4 --h 0.13 --targets 84 --digits 15
             STDOUT "^index,curl,n_neighbors,n_same_side,cond,status\n84,-2,21,21,")
# A periodic box: particle 0 of the lattice x_j = j / 20 gets the images of particles 18 and 19
# behind x = 0 (5 neighbours, as in the interior; 3 without --periodic) and sin(2 pi x) odd about
# it gives a value zero to the field's rounding.
mfv_cli_case(generate_periodic1d EXIT 0 ARGS generate lattice --dim 1 --count 20 --dx 0.05 --field "sin(6.283185307179586*x)"
             --out periodic1d.csv CREATES ${work}/periodic1d.csv)
set_tests_properties(cli_generate_periodic1d PROPERTIES FIXTURES_SETUP periodic1d)
mfv_cli_case(eval_periodic EXIT 0 DEPENDS periodic1d
             ARGS eval --particles periodic1d.csv --scheme cspm --kernel cubic --h 0.07 --periodic x=0:1 --targets 0,5 --digits 6
             STDOUT "^index,value,d_x,n_neighbors,n_same_side,cond,status\n0,-?[0-9.]+e-1[5-9],6.08055,5,5,1,ok\n5,0.967978,")
mfv_cli_case(generate_vector3d EXIT 0
             ARGS generate lattice --dim 3 --count 6 --dx 0.1 --perturb 0.01 --component u=y --component v=z --component w=x
                  --out vector3d.csv CREATES ${work}/vector3d.csv)
set_tests_properties(cli_generate_vector3d PROPERTIES FIXTURES_SETUP vector3d)
mfv_cli_case(eval_curl_3d EXIT 0 DEPENDS vector3d
             ARGS eval --particles vector3d.csv --scheme cspm --operator curl --field u,v,w --kernel cubic --h 0.15 --targets 100 --digits 15
             STDOUT "^index,curl_x,curl_y,curl_z,n_neighbors,n_same_side,cond,status\n100,-1,-1,-1,")

# --- numerical failure: second order with too few same-side neighbours (h = 0.6)
mfv_cli_case(eval_singular EXIT 3 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 0.6 --targets 9,10 --out singular.csv
             CREATES ${work}/singular.csv
             STDERR "2 of 2 particles not evaluated \\(no value printed\\):\nparticle 9: singular \\(2 particles in the neighbour subset for 3 unknowns\\)")
mfv_cli_case(eval_singular_stdout EXIT 3 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 0.6 --targets 10
             STDOUT "\n10,,,,3,2,inf,singular\n")
mfv_cli_case(eval_ill_conditioned EXIT 3 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 1.5 --targets 10 --cond-max 10
             STDOUT "\n10,,,,5,3,163\\.778,ill-conditioned\n" STDERR "condition number 164 above the threshold")
# --- the opt-in lower-order fallback: counted in its own column and on standard error
mfv_cli_case(eval_fallback EXIT 0 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 0.6 --targets 8,9,10 --fallback lower-order --digits 7
             STDOUT "^index,value,d_x,d_xx,n_neighbors,n_same_side,cond,status,fallback\n8,9,1,0,3,3,10\\.8667,ok,\n9,10,1,,3,2,8\\.06091,ok,rdsph1\n10,231,33,,3,2,8\\.06091,ok,rdsph1\n$"
             STDERR "2 of 3 particles evaluated by a lower-order fallback \\(rdsph2 is singular or ill-conditioned there\\):\nparticle 9: singular \\(2 particles in the neighbour subset for 3 unknowns\\); rdsph1, cond 8\\.06\n.*fallbacks used: rdsph1 2\n$")
mfv_cli_case(eval_fallback_fails_too EXIT 3 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 0.6 --targets 9,10 --fallback lower-order --cond-max 5
             STDOUT "\n9,,,,3,2,inf,singular,\n10,,,,3,2,inf,singular,\n$"
             STDERR "2 of 2 particles not evaluated \\(no value printed\\):\nparticle 9: singular \\(2 particles in the neighbour subset for 3 unknowns\\)")
mfv_cli_case(eval_fallback_refused EXIT 2 DEPENDS table1
             ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h 0.6 --fallback lower-order --out refused.csv
             NO_FILE ${work}/refused.csv
             STDERR "option --fallback: lower-order fallback: scheme 'cspm' has none")
mfv_cli_case(eval_fallback_unknown EXIT 2 DEPENDS table1
             ARGS eval --particles table1.csv --scheme rdsph2 --kernel cubic --h 0.6 --fallback pinv
             STDERR "option --fallback: expected none or lower-order, got 'pinv'")

# --- bad input: exit 2, message naming file, line and column; no output file left behind
foreach(case
    "missing_volume|column 'volume': header: missing column 'volume'|bad_missing_volume.csv:1: "
    "non_numeric|column 'f': expected a finite number, got 'abc'|bad_non_numeric.csv:5: "
    "nan|column 'f': expected a finite number, got 'nan' \\(NaN and infinity are not allowed\\)|bad_nan.csv:4: "
    "zero_volume|column 'volume': expected a positive number, got '0'|bad_zero_volume.csv:3: "
    "negative_volume|column 'volume': expected a positive number, got '-1'|bad_negative_volume.csv:4: "
    "row_length|column 'f': expected 4 cells \\(as in the header\\), found 3: the row ends before this column|bad_row_length.csv:4: "
    "duplicate|particle at the same position as the particle on line 2|bad_duplicate.csv:4: ")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 n)
  list(GET parts 1 what)
  list(GET parts 2 where)
  mfv_cli_case(bad_csv_${n} EXIT 2
               ARGS eval --particles ${data}/bad_${n}.csv --scheme cspm --kernel cubic --h 1.5 --out bad_${n}.out
               STDERR "${where}${what}" NO_FILE ${work}/bad_${n}.out)
endforeach()
mfv_cli_case(missing_file EXIT 2 ARGS eval --particles nonexistent.csv --scheme cspm --kernel cubic --h 1
             STDERR "nonexistent.csv: cannot read: No such file or directory")
mfv_cli_case(unknown_scheme EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme rsph9 --kernel cubic --h 1
             STDERR "unknown scheme 'rsph9' \\(known: sph, shepard, cspm, dsph, dsph-fixed, rsph1")
mfv_cli_case(unknown_kernel EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --kernel gauss --h 1
             STDERR "unknown kernel 'gauss'")
mfv_cli_case(kernel_too_rough EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme rsph3 --kernel cubic --h 1.5
             STDERR "kernel cubic is only C2 .*use quintic or wendland-c4")
mfv_cli_case(bad_h EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h -1
             STDERR "option --h: h must be positive")
mfv_cli_case(nan_h EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h nan
             STDERR "option --h: expected a finite number, got 'nan'")
mfv_cli_case(bad_target EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h 1 --targets 3,x
             STDERR "option --targets: expected 'all' or 0-based particle indices, got 'x'")
mfv_cli_case(target_out_of_range EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h 1 --targets 20
             STDERR "target particle 20 does not exist \\(the set has 20 particles, indices from 0\\)")
mfv_cli_case(missing_field EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h 1 --field g
             STDERR "table1.csv: no field column 'g' \\(fields present: f, f_x\\)")
mfv_cli_case(dsph_without_prior EXIT 2 ARGS eval --particles ${data}/no_prior.csv --scheme dsph --kernel cubic --h 1.5
             STDERR "scheme dsph needs the prior gradient of field 'f' in column 'f_x'")
mfv_cli_case(order_misuse EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --order 2 --kernel cubic --h 1
             STDERR "option --order 2 does not apply to scheme 'cspm'")
mfv_cli_case(missing_option EXIT 2 ARGS eval --scheme cspm --kernel cubic --h 1 STDERR "--particles is required")
mfv_cli_case(bad_precision EXIT 2 DEPENDS table1 ARGS eval --particles table1.csv --scheme cspm --kernel cubic --h 1 --precision quad
             STDERR "expected long-double or double")
mfv_cli_case(generate_unknown EXIT 2 ARGS generate seed-fig9 STDERR "unknown layout 'seed-fig9'")
mfv_cli_case(generate_fig6_needs_moves EXIT 2 ARGS generate seed-fig6 STDERR "give the moves with --m and --n")
mfv_cli_case(generate_out_of_range EXIT 2 ARGS generate seed-fig2 --m 0.7 STDERR "outside the paper's range")
mfv_cli_case(generate_bad_polynomial EXIT 2 ARGS generate lattice --dim 2 --count 4 --dx 0.1 --field "x^2+" STDERR "polynomial 'x\\^2\\+'")
mfv_cli_case(generate_lattice EXIT 0 ARGS generate lattice --dim 2 --count 3,2 --dx 0.5 --perturb 0.1 --seed 7 --split-x 0.5
             --field "x*y" STDOUT "# perturbed: uniform in \\[-a, a\\] per coordinate, a = 0.1, SplitMix64 seed = 7\n# field f: f = x\\*y \\(with exact gradient columns\\)\nx,y,volume,side,f,f_x,f_y\n")

# --- the verification runner
set(suite ${PROJECT_SOURCE_DIR}/verify/suites/default.toml)
mfv_cli_case(run_help EXIT 0 ARGS run --help STDOUT "Filters are glob patterns on check ids")
mfv_cli_case(run_filtered EXIT 0 ARGS run --filter "reproduction/1d-perturbed/cubic" --json run.json --junit run.xml
             STDOUT "RESULT: PASS \\(" CREATES ${work}/run.xml)
mfv_cli_case(run_no_match EXIT 2 ARGS run --filter "nothing/here" STDERR "no check of suite 'default' matches the filters")
mfv_cli_case(run_bad_suite EXIT 2 ARGS run ${data}/bad_suite.toml STDERR "bad_suite.toml:9: case 'x': key 'kernels': unknown kernel 'gauss'")
mfv_cli_case(run_missing_suite EXIT 2 ARGS run nowhere.toml STDERR "nowhere.toml: cannot read")
mfv_cli_case(bless_dry_run EXIT 0 ARGS bless --dry-run STDOUT "default.json: [0-9]+ added, [0-9]+ removed, [0-9]+ changed, [0-9]+ unchanged.*dry run: nothing written")
mfv_cli_case(oracle EXIT 0 ARGS oracle STDOUT "stored values recomputed in 50 digits; fewest correct digits 1[5-9]\\.[0-9]; 0 outside their tolerance")

# The default suite (the pre-merge check) is itself a test: every scheme, dimension, class and
# kernel, the seed's tables, the stored references and the canaries.
add_test(NAME default_suite COMMAND mfverify run --junit ${work}/default-suite.xml)
set_tests_properties(default_suite PROPERTIES LABELS "quick;suite" PASS_REGULAR_EXPRESSION "RESULT: PASS")
if(MFV_FULL_TESTS)
  add_test(NAME full_suite COMMAND mfverify run ${PROJECT_SOURCE_DIR}/verify/suites/full.toml --junit ${work}/full-suite.xml)
  set_tests_properties(full_suite PROPERTIES LABELS "full;suite" PASS_REGULAR_EXPRESSION "RESULT: PASS")
endif()

# --- interfaces (CGAL geometry) in eval and generate
mfv_cli_case(generate_disk EXIT 0 ARGS generate lattice --dim 2 --count 11 --dx 0.1 --interface ${data}/disk.toml --on-interface
             --field "x*y" --out disk.csv CREATES ${work}/disk.csv)
set_tests_properties(cli_generate_disk PROPERTIES FIXTURES_SETUP disk)
mfv_cli_case(eval_interface EXIT 0 DEPENDS disk ARGS eval --particles disk.csv --scheme rdsph2 --kernel cubic --h 0.15
             --interface ${data}/disk.toml --targets 0 STDOUT "\n0,")
mfv_cli_case(eval_sides_disagree EXIT 2 ARGS eval --particles ${data}/disk_sides.csv --scheme cspm --kernel cubic --h 0.2
             --interface ${data}/disk.toml
             STDERR "disk_sides.csv: the side column disagrees with .*disk.toml at 1 particles \\(first: row 0, side 0, the interface says 1\\)")
mfv_cli_case(eval_override_sides EXIT 0 ARGS eval --particles ${data}/disk_sides.csv --scheme shepard --kernel cubic --h 0.2
             --interface ${data}/disk.toml --override-sides STDOUT "\n0,")
mfv_cli_case(eval_crack_visibility EXIT 0 ARGS eval --particles ${data}/crack_pair.csv --scheme shepard --kernel cubic --h 0.2
             --interface ${data}/crack.toml STDOUT "index,value,n_neighbors,n_same_side,cond,status\n0,1,1,1,1,ok\n1,2,1,1,1,ok\n2,3\\.[0-9]+,2,1,1,ok\n3,3\\.[0-9]+,2,1,1,ok\n")
mfv_cli_case(bad_polygon EXIT 2 ARGS eval --particles ${data}/disk_sides.csv --scheme cspm --kernel cubic --h 0.2
             --interface ${data}/bowtie.toml STDERR "bowtie.toml: polygon: self-intersecting boundary \\(edge 1 from \\(0, 0\\) meets edge 3 from \\(1, 0\\)\\)")
mfv_cli_case(bad_mesh EXIT 2 ARGS generate lattice --dim 3 --count 3 --dx 0.5 --interface ${data}/open_mesh.toml --field x
             STDERR "open.off: mesh: not closed: the edge from")
mfv_cli_case(bad_interface_key EXIT 2 ARGS eval --particles ${data}/disk_sides.csv --scheme cspm --kernel cubic --h 0.2
             --interface ${data}/badkey.toml STDERR "badkey.toml:2: interface: unknown key 'centre' \\(allowed: type, visibility, center, radius\\)")
mfv_cli_case(bad_interface_type EXIT 2 ARGS eval --particles ${data}/disk_sides.csv --scheme cspm --kernel cubic --h 0.2
             --interface ${data}/badtype.toml STDERR "badtype.toml:1: interface: key 'type': unknown interface type 'blob'")
mfv_cli_case(wrong_dimension_interface EXIT 2 ARGS generate lattice --dim 3 --count 3 --dx 0.5 --interface ${data}/crack.toml --field x
             STDERR "crack.toml: a 2D crack interface used with 3D particles")

# The interface suite: every interface type, particles on the interface.
add_test(NAME geometry_suite COMMAND mfverify run ${PROJECT_SOURCE_DIR}/verify/suites/geometry.toml --junit ${work}/geometry-suite.xml)
set_tests_properties(geometry_suite PROPERTIES LABELS "quick;suite" PASS_REGULAR_EXPRESSION "RESULT: PASS")

# --- compare: two runs of one suite (a fast slice of the default suite), the same results
# against themselves, an edited copy whose passing check's worst error / tolerance grew 50x
# (drift: listed, exit 0; exit 1 with --fail-on-drift), one whose check fails a degree lower.
mfv_cli_case(compare_base EXIT 0 ARGS run --filter "reproduction/1d-uniform/*" --json compare-base.json --quiet
             CREATES ${work}/compare-base.json)
set_tests_properties(cli_compare_base PROPERTIES FIXTURES_SETUP compare_base)
add_test(NAME cli_compare_edit COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/edit_results.py ${work}/compare-base.json
         ${work}/compare-grown.json grow 50)
add_test(NAME cli_compare_edit_regress COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/edit_results.py ${work}/compare-base.json
         ${work}/compare-regressed.json regress)
set_tests_properties(cli_compare_edit cli_compare_edit_regress PROPERTIES LABELS "quick;cli" FIXTURES_REQUIRED compare_base
                     FIXTURES_SETUP compare_edited)
mfv_cli_case(compare_same EXIT 0 DEPENDS compare_base ARGS compare compare-base.json compare-base.json
             STDOUT "COMPARE: SAME \\(no changes\\)")
mfv_cli_case(compare_drift EXIT 0 DEPENDS compare_edited ARGS compare compare-base.json compare-grown.json --markdown compare.md
             STDOUT "drift \\(1\\):
  reproduction/1d-uniform/[^ ]+: [0-9.e-]+ -> [0-9.e-]+ \\(50x\\)
.*COMPARE: NOT WORSE \\(drift listed\\) \\(1 drift\\)"
             CREATES ${work}/compare.md)
mfv_cli_case(compare_drift_fails EXIT 1 DEPENDS compare_edited ARGS compare compare-base.json compare-grown.json --fail-on-drift
             STDOUT "1 drift")
mfv_cli_case(compare_regressed EXIT 1 DEPENDS compare_edited ARGS compare compare-base.json compare-regressed.json
             STDOUT "newly failing \\(1\\):
  reproduction/1d-uniform/[^ ]+: pass -> fail

achieved degree lowered \\(1\\):.*COMPARE: WORSE")

# ... and on a real peer (full tier; skipped without Debian's python3-pysph): PySPH's
# GradientCorrection always corrected as the base, with its default threshold as the head.
if(MFV_FULL_TESTS)
  add_test(NAME cli_compare_pysph COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pysph_compare.py $<TARGET_FILE:mfverify>
           ${work}/pysph-compare)
  set_tests_properties(cli_compare_pysph PROPERTIES LABELS "full;cli" SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# --- history: three runs recorded (out of date order), show, history compare as compare, the
# trend report, concurrent records into one new file (tests/cli/history_cli.py). Its report is
# the history page of the browser test below.
add_test(NAME cli_history COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/history_cli.py $<TARGET_FILE:mfverify> ${work}/history
         ${work}/compare-base.json ${work}/compare-grown.json ${work}/compare-regressed.json)
set_tests_properties(cli_history PROPERTIES LABELS "quick;cli" FIXTURES_REQUIRED "compare_base;compare_edited" FIXTURES_SETUP history_report)

# --- particle files: the same particles as CSV, VTU, VTP and HDF5 give the same eval output bit for
# bit; eval --out X.vtu / X.h5 read by meshio and h5py; a suite of file cases; damaged files
# (tests/cli/particle_files_cli.py; skipped, 77, without numpy, meshio or h5py).
add_test(NAME cli_particle_files COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/particle_files_cli.py $<TARGET_FILE:mfverify>
         ${PROJECT_SOURCE_DIR} ${work}/particle-files)
set_tests_properties(cli_particle_files PROPERTIES LABELS "quick;cli" SKIP_RETURN_CODE 77 TIMEOUT 300)

# --- the CI templates of examples/ci, their commands run as GitHub Actions and GitLab CI would on
# a fake solver repository: main, a branch that breaks the scheme, main again (skipped, 77,
# without git, a git checkout or python3-yaml).
add_test(NAME cli_ci_templates COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ci_templates.py $<TARGET_FILE:mfverify>
         ${PROJECT_SOURCE_DIR} ${work}/ci-templates)
set_tests_properties(cli_ci_templates PROPERTIES LABELS "quick;cli" SKIP_RETURN_CODE 77 TIMEOUT 300)

# --- the HTML reports in a real browser (full tier; skipped, 77, without Debian's chromium): the
# committed seed, convergence and operator reports and a history report; and the canary, a page
# with every fault the test looks for, each of which it must find.
if(MFV_FULL_TESTS)
  file(GLOB operator_pages ${PROJECT_SOURCE_DIR}/reports/operators/*.html)
  add_test(NAME cli_html_reports COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/html_reports.py chromium ${work}/html
           ${PROJECT_SOURCE_DIR}/reports/seed/index.html ${PROJECT_SOURCE_DIR}/reports/convergence/index.html ${operator_pages}
           ${work}/history/report/index.html)
  set_tests_properties(cli_html_reports PROPERTIES LABELS "full;cli" SKIP_RETURN_CODE 77 TIMEOUT 600 FIXTURES_REQUIRED history_report)
  add_test(NAME cli_html_reports_canary COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/html_reports.py --canary chromium
           ${work}/html-canary ${data}/broken-report.html)
  set_tests_properties(cli_html_reports_canary PROPERTIES LABELS "full;cli" SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()

# --- continuous forms: error decomposition and convergence to the continuous limit
mfv_cli_case(continuous_decomposition EXIT 0 DEPENDS disk ARGS continuous --particles disk.csv --scheme rdsph2 --kernel cubic --h 0.15
             --side-function "0=1 + x*y" --side-function "1=2 - x^2" --interface ${data}/disk.toml --out decomposition.csv
             STDOUT "max\\|smoothing\\|.*\ninterface " CREATES ${work}/decomposition.csv)
mfv_cli_case(continuous_convergence EXIT 0 ARGS continuous --convergence --dim 1 --scheme shepard --kernel cubic --h 0.3 --length 3
             --ratio 2.6 --levels 4 --function "1 + x^2" STDOUT "fitted order \\(least squares, levels above 1e-11\\): interior [0-9.]+, boundary [0-9.]+")
# An operator's split from its components': rsph2's Laplacian (the trace) of a quadratic has no
# smoothing or discretisation error at any particle; cspm's divergence of a vector field does.
mfv_cli_case(continuous_operator_laplacian EXIT 0 DEPENDS disk ARGS continuous --particles disk.csv --scheme rsph2 --kernel cubic
             --h 0.15 --operator laplacian --function "x^2 + 3*x*y"
             STDOUT "rsph2 laplacian cubic h = 0.15.*
interior-perturbed +[0-9]+ +[0-9.]+e-1[0-9] +[0-9.]+e-1[0-9]")
mfv_cli_case(continuous_operator_divergence EXIT 0 DEPENDS disk ARGS continuous --particles disk.csv --scheme cspm --kernel cubic
             --h 0.15 --operator divergence --component "x^2" --component "y^2" STDOUT "cspm divergence cubic h = 0.15")
# Per-particle h with h as a field of position: rsph2's split of a quadratic vanishes in the
# scatter mode too (the continuous form integrates W(y - x, h(y))).
mfv_cli_case(continuous_h_field EXIT 0 DEPENDS disk ARGS continuous --particles disk.csv --scheme rsph2 --kernel cubic
             --h per-particle --h-mode scatter --h-field "0.12 + 0.02*x" --function "x^2 + 3*x*y"
             STDOUT "rsph2 cubic h = per-particle \\(scatter, the field 0.12 \\+ 0.02\\*x\\).*
interior-uniform +[0-9]+ +[0-9.]+e-1[0-9] +[0-9.]+e-1[0-9]")
mfv_cli_case(continuous_needs_field EXIT 2 DEPENDS disk ARGS continuous --particles disk.csv --scheme cspm --kernel cubic --h 0.15
             STDERR "give the field with --function EXPR or --side-function S=EXPR")
mfv_cli_case(continuous_crack EXIT 3 ARGS continuous --particles ${data}/crack_pair.csv --scheme cspm --kernel cubic --h 0.2
             --interface ${data}/crack.toml --function x STDERR "could not be decomposed")

# --- convergence studies and reports
# The convergence suite: observed orders of rsph-k / rdsph-k within their bands, SPH's gradient
# not converging on perturbed particles.
add_test(NAME convergence_suite COMMAND mfverify run ${PROJECT_SOURCE_DIR}/verify/suites/convergence.toml --junit ${work}/convergence-suite.xml)
set_tests_properties(convergence_suite PROPERTIES LABELS "quick;suite" PASS_REGULAR_EXPRESSION "RESULT: PASS")
# The operators suite: every Laplacian, divergence and curl side by side, conservation, and the
# studies of reports/operators (about 50 s: the full tier; the main job regenerates that report).
if(MFV_FULL_TESTS)
  add_test(NAME operators_suite COMMAND mfverify run ${PROJECT_SOURCE_DIR}/verify/suites/operators.toml --junit ${work}/operators-suite.xml)
  set_tests_properties(operators_suite PROPERTIES LABELS "full;suite" PASS_REGULAR_EXPRESSION "RESULT: PASS")
endif()
mfv_cli_case(run_convergence_filtered EXIT 0 ARGS run ${PROJECT_SOURCE_DIR}/verify/suites/convergence.toml --progress
             --filter "convergence/2d-sph-interior/*"
             STDOUT "convergence +3 checks: 3 pass" STDERR "study 1/1: sph cubic on 2d-sph-interior \\(2D, 5 levels\\)\n  level 1/5")
mfv_cli_case(report_seed EXIT 0 ARGS report --seed --out seed-report STDOUT "seed report: seed-report/index.html \\([0-9]+ plots and pages, [0-9]+ numbers\\)"
             CREATES ${work}/seed-report/fig9-dsph.svg)
mfv_cli_case(report_convergence EXIT 0 ARGS report ${PROJECT_SOURCE_DIR}/verify/suites/convergence.toml --out conv-report --quiet
             STDOUT "sph cubic 2D on 2d-sph-interior: 5 levels up to 66049 particles, 3 of 3 orders within the band"
             CREATES ${work}/conv-report/2d-study-cubic-rsph2-interior-perturbed.svg)
mfv_cli_case(report_needs_what EXIT 2 ARGS report STDERR "give either --seed or a SUITE")
mfv_cli_case(report_needs_out EXIT 2 ARGS report ${suite} STDERR "give --out DIR for the report")
mfv_cli_case(report_no_convergence EXIT 2 ARGS report ${suite} --out none STDERR "the suite has no convergence check")
mfv_cli_case(bad_convergence_band EXIT 2 ARGS run ${data}/bad_convergence.toml STDERR "bad_convergence.toml:16: check 1: key 'band': expected a positive width")
mfv_cli_case(converge_1d EXIT 0 ARGS converge --dim 1 --scheme rsph2 --kernel cubic --count 33 --field "sin(3*x + 0.2) + exp(x)"
             STDOUT "PASS rsph2 1D interior-perturbed d_x: order [0-9.]+ \\(L2, levels [0-4]\\.\\.4; Linf [0-9.]+\\), expected 2 \\+- 0\\.3"
             STDERR "level 5/5")
# SPH on perturbed particles: the interior gradient does not converge (order ~0, as claimed); the
# boundary value's order (-0.5 over levels 2..4) is below the one-sided band: exit 1.
mfv_cli_case(converge_sph_does_not_converge EXIT 1 ARGS converge --dim 1 --scheme sph --kernel cubic --count 33 --field "sin(3*x + 0.2)" --quiet
             STDOUT "PASS sph 1D interior-perturbed d_x: order -?0\\.[0-9]+ .*expected 0 \\+- 0\\.3")
# The operators on a periodic box: rsph2's divergence of a periodic vector field converges at
# claim + 1 - 1 = 2, every particle interior; Brookshaw's Laplacian on the same jittered lattice
# diverges like 1/h.
mfv_cli_case(converge_periodic_divergence EXIT 0 ARGS converge --dim 2 --scheme rsph2 --kernel quintic --count 16 --levels 3
             --periodic x,y --perturb 0.15 --operator divergence --component "sin(6.283185307179586*x + 0.3)*cos(6.283185307179586*y)"
             --component "cos(6.283185307179586*y)*sin(6.283185307179586*x)" --quiet
             STDOUT "periodic in x, y.*PASS rsph2 2D interior-perturbed div: order [0-9.]+ .*expected 2 \\+- 0\\.3")
mfv_cli_case(converge_periodic_brookshaw EXIT 0 ARGS converge --dim 2 --scheme brookshaw --kernel quintic --count 16 --levels 3
             --periodic x,y --perturb 0.15 --operator laplacian --field "sin(6.283185307179586*x)*cos(6.283185307179586*y)" --quiet
             STDOUT "PASS brookshaw 2D interior-perturbed lap: order -[0-9.]+ .*expected -1 \\+- 0\\.3")
mfv_cli_case(converge_not_applicable EXIT 2 ARGS converge --dim 2 --scheme rsph3 --kernel cubic --field x
             STDERR "scheme 'rsph3': not applicable: rsph3 needs a kernel with 3 continuous derivatives; cubic has 2")
mfv_cli_case(converge_bad_field EXIT 2 ARGS converge --dim 1 --scheme rsph1 --kernel cubic --field "x^2+" STDERR "polynomial 'x\\^2\\+'")
mfv_cli_case(converge_side_fields EXIT 2 ARGS converge --dim 2 --scheme rdsph1 --kernel cubic --split-x 0.53
             STDERR "give the field per side with --side-field")

# --- a user's scheme: plugin, subprocess, mutants (docs/plugins.md, docs/external.md)
mfv_cli_case(run_plugin EXIT 0 ARGS run --plugin $<TARGET_FILE:example_cspm_plugin> --filter */2d-perturbed/*
             STDOUT "user-cspm +2D .*same-as +[0-9]+ checks: [0-9]+ pass, 0 fail, 0 error.*RESULT: PASS")
mfv_cli_case(run_plugin_missing EXIT 2 ARGS run --plugin /nonexistent/libx.so STDERR "/nonexistent/libx.so: no such plugin file")
mfv_cli_case(run_plugin_not_a_library EXIT 2 ARGS run --plugin ${PROJECT_SOURCE_DIR}/README.md STDERR "README.md: cannot load the plugin")
mfv_cli_case(run_external_python EXIT 0
             ARGS run --external "python3 ${PROJECT_SOURCE_DIR}/examples/external/cspm.py" --name py-cspm --claims 0,1
                  --same-as cspm --filter */1d-perturbed/cubic/*
             STDOUT "py-cspm +1D .*reproduction +[0-9]+ checks: [0-9]+ pass, 0 fail.*same-as +[0-9]+ checks: [0-9]+ pass, 0 fail.*RESULT: PASS")
mfv_cli_case(run_external_cpp EXIT 0
             ARGS run --external $<TARGET_FILE:example_cspm_external> --name cpp-cspm --claims 0,1 --same-as cspm --filter */3d-*/wendland-c2/*
             STDOUT "cpp-cspm +3D .*RESULT: PASS")
mfv_cli_case(run_external_wrong_claim EXIT 1
             ARGS run --external $<TARGET_FILE:example_cspm_external> --name cpp-cspm-overclaims --claims 1,1 --filter */2d-perturbed/cubic/*
             STDOUT "cpp-cspm-overclaims 2D interior-perturbed value: reproduces degree 0, claims 1")
mfv_cli_case(run_external_needs_claims EXIT 2 ARGS run --external true STDERR "--external needs --claims")
mfv_cli_case(run_external_bad_claims EXIT 2 ARGS run --external true --claims 0,x STDERR "--claims: 'x' is not an integer from -1 to 3")
mfv_cli_case(run_external_exits_nonzero EXIT 2 ARGS run --external "echo no licence >&2 && false" --name x --claims 0 --filter */1d-uniform/cubic/*
             STDOUT "external scheme 'x' \\(case 1d-uniform, kernel cubic, field 1 on side 0\\): exited with status 1.*no licence")
mfv_cli_case(run_external_name_taken EXIT 2 ARGS run --external true --name cspm --claims 0 STDERR "external scheme 'cspm': the name is taken by a built-in")
mfv_cli_case(mutants_quick EXIT 0 ARGS mutants --filter */1d-perturbed/cubic/* --filter */2d-graded/cubic/*
             STDOUT "mutant-cspm-gradient-sign +killed.*kill rate: [0-9]+ of 21 mutants flagged.*unmutated twins: 6 of 6 pass \\(0 false alarms\\)")
mfv_cli_case(random_100 EXIT 0 ARGS random --count 100
             STDOUT "configurations: 100 \\(1D [0-9]+, 2D [0-9]+, 3D [0-9]+\\); checks: [0-9]+; failed: 0; errors: 0.*RESULT: PASS \\(no false alarm\\)")
mfv_cli_case(random_catches_a_broken_scheme EXIT 1 ARGS random --count 20 --scheme cspm-sign-flip
             STDOUT "fail reproduction/random-[0-9]+/.*/cspm-sign-flip/.*RESULT: FAIL")
mfv_cli_case(random_zero EXIT 2 ARGS random --count 0 STDERR "--count must be at least 1")
mfv_cli_case(run_claims_without_external EXIT 2 ARGS run --claims 0,1 STDERR "--claims requires --external")
mfv_cli_case(bench_small EXIT 0 ARGS bench --sections rates --n 400 --repeats 1 --schemes cspm,rdsph2 --dims 2 --precision double,long-double
             STDOUT "machine: .*generic +cspm +2 +double +1 +400 .*batch +cspm +2 +double +1 +400 .*generic +rdsph2 +2 +long double +1 +400 ")
mfv_cli_case(bench_bad_section EXIT 2 ARGS bench --sections speed STDERR "--sections: 'speed' is not one of rates, threads, scaling, arithmetic, bound, variable-h, suite")
mfv_cli_case(bench_bound EXIT 0 ARGS bench --sections bound --n 400 --repeats 1 --dims 2,3 --precision double,long-double
             STDOUT "== bound: .*\n2 +double +[0-9.e+]+ +[0-9.]+ +[0-9.e+]+ .*\n3 +double .*\n2 +long double .*\n3 +long double ")
mfv_cli_case(bench_bad_precision EXIT 2 ARGS bench --n 400 --repeats 1 --precision quad STDERR "--precision: 'quad' is not double or long-double")
mfv_cli_case(bench_shuffled EXIT 0 ARGS bench --sections rates --n 400 --repeats 1 --schemes cspm --dims 2 --precision double --numbering shuffled
             STDOUT "numbered at random \\(shuffle, seed 2\\).*batch +cspm +2 +double +1 +400 ")
mfv_cli_case(bench_reversed EXIT 0 ARGS bench --sections rates --n 400 --repeats 1 --schemes cspm --dims 2 --precision double --numbering reversed
             STDOUT "numbered with the last axis fastest \\(y in 2D, z in 3D\\).*batch +cspm +2 +double +1 +400 ")
mfv_cli_case(bench_bad_numbering EXIT 2 ARGS bench --numbering sorted STDERR "--numbering: sorted not in \\{lattice,reversed,shuffled\\}")
mfv_cli_case(bench_particles_numbering EXIT 2 ARGS bench --particles none.csv --h 1 --numbering shuffled STDERR "--numbering excludes --particles")
mfv_cli_case(bench_particles_sections EXIT 2 ARGS bench --particles none.csv --h 1 --sections rates STDERR "--sections excludes --particles")
mfv_cli_case(bench_particles_n EXIT 2 ARGS bench --particles none.csv --h 1 --n 400 STDERR "--n excludes --particles")
mfv_cli_case(bench_h_without_particles EXIT 2 ARGS bench --sections rates --h 0.01 STDERR "--h requires --particles")
mfv_cli_case(bench_particles_missing EXIT 2 ARGS bench --particles none.csv --h 1 STDOUT "^$" STDERR "none.csv: cannot read")
mfv_cli_case(generate_bench_lattice EXIT 0 ARGS generate lattice --dim 2 --count 20 --dx 0.05 --perturb 0.005 --field "x*y" --out bench20.csv
             CREATES ${work}/bench20.csv)
set_tests_properties(cli_generate_bench_lattice PROPERTIES FIXTURES_SETUP bench20)
mfv_cli_case(bench_particles_file EXIT 0 DEPENDS bench20
             ARGS bench --particles bench20.csv --h 0.065 --repeats 1 --precision double,long-double --bound --values bench20_values.csv
             STDOUT "result: cspm double with-search .*result: packed double .*result: cspm long-double with-search "
             CREATES ${work}/bench20_values.csv)

# --- determinism: same bits for 1 and 2 threads and on a second run (tests/cli/determinism.cmake)
function(mfv_determinism_case name drop setup)
  list(JOIN ARGN "|" joined)
  string(REPLACE ";" "|" setup_joined "${setup}")
  add_test(NAME determinism_${name} COMMAND ${CMAKE_COMMAND} -DMFVERIFY=$<TARGET_FILE:mfverify> "-DARGS=${joined}"
           -DWORKDIR=${work} -DNAME=determinism_${name} "-DDROP=${drop}" "-DSETUP=${setup_joined}"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
  set_tests_properties(determinism_${name} PROPERTIES LABELS "quick;cli;determinism")
endfunction()
set(lattice3 generate lattice --dim 3 --count 12 --dx 0.1 --perturb 0.02 --seed 7 --field "sin(2*x)*cos(y)+z*z"
    --out determinism_lattice3.csv)
foreach(precision long-double double)
  mfv_determinism_case(eval_rdsph2_3d_${precision} "^$" "${lattice3}" eval --particles determinism_lattice3.csv
                       --scheme rdsph2 --kernel cubic --h 0.13 --precision ${precision} --out @OUT@)
  mfv_determinism_case(eval_cspm_3d_${precision} "^$" "${lattice3}" eval --particles determinism_lattice3.csv
                       --scheme cspm --kernel quintic --h 0.09 --precision ${precision} --out @OUT@)
endforeach()
mfv_determinism_case(suite_3d_rdsph2 "\"seconds\"" "" run --filter reproduction/*/*/rdsph2/* --json @OUT@)

# --- per-particle h: a graded lattice with an h column, evaluated in each mode
mfv_cli_case(generate_h_column EXIT 0 ARGS generate lattice --dim 2 --count 12 --dx 0.1 --grading 1.05 --perturb 0.01
             --h-over-spacing 1.4 --field x^2-3*x*y+y --out graded_h.csv CREATES ${work}/graded_h.csv)
set_tests_properties(cli_generate_h_column PROPERTIES FIXTURES_SETUP graded_h)
foreach(mode gather scatter mean average)
  # rsph2 reproduces the quadratic in every mode: d_xx = 2, d_xy = -3 printed exactly.
  mfv_cli_case(eval_h_per_particle_${mode} EXIT 0 DEPENDS graded_h
               ARGS eval --particles graded_h.csv --scheme rsph2 --kernel quintic --h per-particle --h-mode ${mode} --targets 70 --digits 12
               STDOUT "\n70,0.[0-9]+,-?[0-9.e-]+,[0-9.e-]+,2,-3,")
endforeach()
mfv_cli_case(generate_step_and_grading EXIT 2 ARGS generate lattice --dim 2 --count 8 --dx 0.1 --grading 1.05 --step 2 --field x
             STDERR "option --step: not with --grading")

# --- wall particles: a solver's wall boundary condition judged at the near-wall particles
# (examples/external/cspm_walls.py): Adami et al.'s extrapolation reproduces constants only there,
# a linear extrapolation keeps CSPM's first order
mfv_cli_case(walls_adami_bc EXIT 1
             ARGS run --external "python3 ${PROJECT_SOURCE_DIR}/examples/external/cspm_walls.py --bc adami" --name walls-cspm
                  --claims 0,1 --filter "reproduction/walls-2d-box/cubic/*"
             STDOUT "walls-cspm 2D near-wall d_x: reproduces degree 0, claims 1")
mfv_cli_case(walls_linear_bc EXIT 0
             ARGS run --external "python3 ${PROJECT_SOURCE_DIR}/examples/external/cspm_walls.py --bc linear" --name walls-cspm
                  --claims 0,1 --filter "reproduction/walls-2d-box/cubic/*"
             STDOUT "RESULT: PASS")
mfv_cli_case(generate_walls EXIT 0 ARGS generate lattice --dim 2 --count 6 --dx 0.1 --walls 2 --field x --out walls.csv
             CREATES ${work}/walls.csv)
set_tests_properties(cli_generate_walls PROPERTIES FIXTURES_SETUP walls)
# eval prints the fluid rows only: 36 particles and the header (the 64 walls are neighbours)
mfv_cli_case(eval_walls_fluid_rows EXIT 0 DEPENDS walls ARGS eval --particles walls.csv --scheme cspm --kernel cubic --h 0.1
             STDOUT "\n35,[^\n]*ok\n$")
mfv_cli_case(eval_wall_target EXIT 2 DEPENDS walls ARGS eval --particles walls.csv --scheme cspm --kernel cubic --h 0.1 --targets 40
             STDERR "target particle 40 is a wall particle \\(kind wall\\): walls are neighbours, never evaluated")
mfv_cli_case(generate_circle EXIT 0 ARGS generate circle --dim 2 --radius 0.5 --dx 0.1 --walls 2 --field x*y STDOUT "disk of radius 0.5")

# --- plugin ABI version 3: a scheme reading per-particle h and the pair-kernel mode equals sph in
# every mode; one that swaps gather and scatter is caught where they differ
mfv_cli_case(plugin_v3_per_particle_h EXIT 0 ARGS run --plugin $<TARGET_FILE:vh_sph_plugin> --filter same-as/vh-2d-*/cubic/vh-sph --quiet
             STDOUT "RESULT: PASS \\(24 checks: 24 pass")
mfv_cli_case(plugin_v3_swapped_modes EXIT 1 ARGS run --plugin $<TARGET_FILE:vh_sph_plugin>
             --filter same-as/vh-2d-smooth.scatter/cubic/vh-sph-swapped --quiet STDOUT "RESULT: FAIL")
