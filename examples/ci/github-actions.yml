# MFVerify's consistency suite for a solver repository on GitHub Actions.
# Copy to .github/workflows/consistency.yml and set the variables under `env`.
#
# On every push to the main branch and every pull request: builds MFVerify (the build is cached
# per MFVERIFY_REF) and your scheme, runs your suite, compares the results with the last ones of
# the main branch and writes the comparison to the job summary. The job fails when the suite
# fails or when the comparison finds something worse (a check newly failing, an achieved degree
# lowered: mfverify compare's exit status). On the main branch it also records the run in the
# history database and draws the trend report; the database and main's last results are kept in
# the Actions cache (pull requests restore them from the main branch's entries), the results and
# the report are uploaded as an artifact. examples/ci/README.md says what each step does.
name: consistency
on:
  push:
    branches: [main]
  pull_request:

env:
  MFVERIFY_GIT: https://github.com/your-org/mfverify.git  # where MFVerify's sources are
  MFVERIFY_REF: main                                     # the branch or tag of them to build
  MFVERIFY_PREFIX: /opt/mfverify                         # where MFVerify is installed (cached)
  BUILD_SCHEME: cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2
  SUITE: ci/consistency.toml                             # your suite (MFVerify's docs/tutorial.md)
  SCHEME_ARGS: --plugin build/libmy_scheme.so            # how mfverify finds your scheme (mfverify run --help)
  MAIN_BRANCH: main

jobs:
  consistency:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - name: Tools
        run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates

      - uses: actions/checkout@v4

      - name: Cache MFVerify
        uses: actions/cache@v4
        with:
          path: ${{ env.MFVERIFY_PREFIX }}
          key: mfverify-${{ env.MFVERIFY_REF }}

      - name: Build MFVerify
        run: |
          # Its Debian packages are needed on every run; the build only when the cache has none.
          src="$RUNNER_TEMP/mfverify-src"
          git clone --quiet --depth 1 --branch "$MFVERIFY_REF" "$MFVERIFY_GIT" "$src"
          "$src/scripts/install-deps.sh"
          if [ ! -x "$MFVERIFY_PREFIX/bin/mfverify" ]; then
            cmake -S "$src" -B "$RUNNER_TEMP/mfverify-build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_INSTALL_PREFIX="$MFVERIFY_PREFIX"
            cmake --build "$RUNNER_TEMP/mfverify-build" -j"$(nproc)"
            cmake --install "$RUNNER_TEMP/mfverify-build"
          fi
          echo "$MFVERIFY_PREFIX/bin" >> "$GITHUB_PATH"

      - name: Build the scheme
        run: eval "$BUILD_SCHEME"

      - name: Restore the main branch's results and history
        uses: actions/cache/restore@v4
        with:
          path: mfverify-history
          key: mfverify-history-${{ github.sha }}
          restore-keys: mfverify-history-

      - name: Run the suite
        run: |
          mkdir -p mfverify-out mfverify-history
          status=0
          eval "mfverify run \"\$SUITE\" $SCHEME_ARGS --json mfverify-out/results.json --junit mfverify-out/results.xml" \
            "--report mfverify-out/summary.md --quiet" || status=$?
          echo "MFVERIFY_RUN=$status" >> "$GITHUB_ENV"

      - name: Compare with the main branch
        run: |
          status=0
          if [ ! -f mfverify-out/results.json ]; then
            echo "The suite wrote no results (mfverify run exited $MFVERIFY_RUN): see the log." >> "$GITHUB_STEP_SUMMARY"
          elif [ -f mfverify-history/main.json ]; then
            mfverify compare mfverify-history/main.json mfverify-out/results.json --markdown mfverify-out/compare.md || status=$?
            cat mfverify-out/compare.md >> "$GITHUB_STEP_SUMMARY"
          else
            echo "No results of $MAIN_BRANCH are stored yet: nothing to compare with." >> "$GITHUB_STEP_SUMMARY"
          fi
          echo "MFVERIFY_COMPARE=$status" >> "$GITHUB_ENV"

      - name: Record the run (main branch)
        run: |
          if [ "$GITHUB_EVENT_NAME" = push ] && [ "$GITHUB_REF_NAME" = "$MAIN_BRANCH" ] && [ -f mfverify-out/results.json ]; then
            mfverify history record --db mfverify-history/history.db --commit "$GITHUB_SHA" \
              --date "$(git log -1 --format=%cI)" --label "$MAIN_BRANCH" mfverify-out/results.json
            cp mfverify-out/results.json mfverify-history/main.json
            mfverify history report --db mfverify-history/history.db --out mfverify-history/report
          fi

      - name: Keep the main branch's results and history
        if: always() && github.event_name == 'push' && github.ref_name == env.MAIN_BRANCH
        uses: actions/cache/save@v4
        with:
          path: mfverify-history
          key: mfverify-history-${{ github.sha }}

      - name: Upload the results
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: mfverify
          path: |
            mfverify-out
            mfverify-history

      - name: Verdict
        run: |
          echo "mfverify run: exit $MFVERIFY_RUN; mfverify compare with $MAIN_BRANCH: exit $MFVERIFY_COMPARE"
          [ "$MFVERIFY_RUN" = 0 ] && [ "$MFVERIFY_COMPARE" = 0 ]
