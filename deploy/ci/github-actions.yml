# GitHub Actions: build tofir and run the clear-air safety suite headless on every push and pull
# request (docs/deploy.md "Continuous integration"). Copy to .github/workflows/tofir-test.yml.
# The JUnit report and the folders of the scenarios that did not pass are kept as artifacts.
# On a schedule (nightly), and when started by hand, the whole test suite also runs under ASan,
# UBSan and LeakSanitizer (scripts/sanitize.sh, docs/testing.md "Sanitizers"; its build alone
# takes longer than a push's CI on two cores).
name: tofir test
on:
  push:
  pull_request:
  workflow_dispatch:
  schedule:
    - cron: "0 2 * * *"
jobs:
  safety-suite:
    runs-on: ubuntu-latest
    container: debian:bookworm   # scripts/install-deps.sh installs Debian packages
    timeout-minutes: 180
    steps:
      - name: Install git and sudo for the checkout and install-deps.sh
        run: apt-get update && apt-get install -y --no-install-recommends git sudo ca-certificates
      - uses: actions/checkout@v4
      - name: Dependencies (Debian packages)
        run: apt-get update && scripts/install-deps.sh
      - name: Build
        run: |
          cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
          cmake --build build --target tofir
      - name: tofir test assets/tests/clear
        # Headless: tofir test runs each scenario with --no-previews, nothing opens a display.
        run: build/app/tofir test assets/tests/clear --junit report.xml --json results.json
      - name: Collect the runs that did not pass
        if: ${{ !cancelled() }}
        run: |
          if [ -f results.json ]; then
            python3 deploy/ci/collect_failed_runs.py results.json failed-runs
          fi
      - uses: actions/upload-artifact@v4
        if: ${{ !cancelled() }}
        with:
          name: tofir-test
          path: |
            report.xml
            results.json
            failed-runs/
          if-no-files-found: warn
  sanitizers:
    if: ${{ github.event_name == 'schedule' || github.event_name == 'workflow_dispatch' }}
    runs-on: ubuntu-latest
    container: debian:bookworm
    timeout-minutes: 240
    steps:
      - name: Install git and sudo for the checkout and install-deps.sh
        run: apt-get update && apt-get install -y --no-install-recommends git sudo ca-certificates
      - uses: actions/checkout@v4
      - name: Dependencies (Debian packages)
        run: apt-get update && scripts/install-deps.sh
      - name: Whole suite under ASan, UBSan and LeakSanitizer
        run: scripts/sanitize.sh
