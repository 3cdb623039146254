# MFVerify's consistency suite for a solver repository on GitLab CI.
# Copy to .gitlab-ci.yml (or include it) and set the variables.
#
# On every pipeline: builds MFVerify (the build is cached per MFVERIFY_REF) and your scheme, runs
# your suite, and compares the results with the last ones of the main branch, which it downloads
# from the artifacts of the main branch's last successful `consistency` job (with the job token:
# no other secret is needed). The comparison is the artifact mfverify-out/compare.md (exposed in
# merge requests); the JUnit file shows every check in the merge request's test report. The job
# fails when the suite fails or when the comparison finds something worse (a check newly failing,
# an achieved degree lowered). On the main branch it also records the run in the history
# database (carried from job to job as an artifact) and draws the trend report.
# examples/ci/README.md says what each step does.
variables:
  MFVERIFY_GIT: https://gitlab.com/your-group/mfverify.git  # where MFVerify's sources are
  MFVERIFY_REF: main                                       # the branch or tag of them to build
  MFVERIFY_PREFIX: $CI_PROJECT_DIR/.mfverify               # where MFVerify is installed (cached)
  BUILD_SCHEME: cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2
  SUITE: ci/consistency.toml                               # your suite (MFVerify's docs/tutorial.md)
  SCHEME_ARGS: --plugin build/libmy_scheme.so              # how mfverify finds your scheme (mfverify run --help)
  MAIN_BRANCH: main

consistency:
  image: debian:12
  cache:
    key: mfverify-$MFVERIFY_REF
    paths:
      - .mfverify/
  script:
    - apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates curl
    - |
      # Its Debian packages are needed on every run; the build only when the cache has none.
      src="$(mktemp -d)/mfverify-src"
      git clone --quiet --depth 1 --branch "$MFVERIFY_REF" "$MFVERIFY_GIT" "$src"
      "$src/scripts/install-deps.sh"
      if [ ! -x "$MFVERIFY_PREFIX/bin/mfverify" ]; then
        cmake -S "$src" -B "$src-build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_INSTALL_PREFIX="$MFVERIFY_PREFIX"
        cmake --build "$src-build" -j"$(nproc)"
        cmake --install "$src-build"
      fi
    - export PATH="$MFVERIFY_PREFIX/bin:$PATH"
    - eval "$BUILD_SCHEME"
    - |
      # The main branch's last results and history: artifacts of its last successful job.
      mkdir -p mfverify-out mfverify-history
      for f in main.json history.db; do
        curl --silent --fail --location --output "mfverify-history/$f" --header "JOB-TOKEN: $CI_JOB_TOKEN" \
          "$CI_API_V4_URL/projects/$CI_PROJECT_ID/jobs/artifacts/$MAIN_BRANCH/raw/mfverify-history/$f?job=$CI_JOB_NAME" \
          || rm -f "mfverify-history/$f"
      done
    - |
      run_status=0
      eval "mfverify run \"\$SUITE\" $SCHEME_ARGS --json mfverify-out/results.json --junit mfverify-out/results.xml" \
        "--report mfverify-out/summary.md --quiet" || run_status=$?
    - |
      compare_status=0
      if [ ! -f mfverify-out/results.json ]; then
        echo "The suite wrote no results (mfverify run exited $run_status): see the log." > mfverify-out/compare.md
      elif [ -f mfverify-history/main.json ]; then
        mfverify compare mfverify-history/main.json mfverify-out/results.json --markdown mfverify-out/compare.md || compare_status=$?
      else
        echo "No results of $MAIN_BRANCH are stored yet: nothing to compare with." > mfverify-out/compare.md
      fi
    - |
      if [ "$CI_COMMIT_BRANCH" = "$MAIN_BRANCH" ] && [ -f mfverify-out/results.json ]; then
        mfverify history record --db mfverify-history/history.db --commit "$CI_COMMIT_SHA" \
          --date "$CI_COMMIT_TIMESTAMP" --label "$MAIN_BRANCH" mfverify-out/results.json
        cp mfverify-out/results.json mfverify-history/main.json
        mfverify history report --db mfverify-history/history.db --out mfverify-history/report
      fi
    - echo "mfverify run exit $run_status; mfverify compare with $MAIN_BRANCH exit $compare_status"
    - '[ "$run_status" = 0 ] && [ "$compare_status" = 0 ]'
  artifacts:
    when: always
    expose_as: mfverify
    paths:
      - mfverify-out/
      - mfverify-history/
    reports:
      junit: mfverify-out/results.xml
