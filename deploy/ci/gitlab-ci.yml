# GitLab CI: build tofir and run the clear-air safety suite headless (docs/deploy.md "Continuous
# integration"). Copy to .gitlab-ci.yml (or include it). GitLab shows report.xml in the merge
# request's test report; the folders of the scenarios that did not pass are kept as artifacts.
# The job tofir-sanitizers runs the whole test suite under ASan, UBSan and LeakSanitizer
# (scripts/sanitize.sh, docs/testing.md "Sanitizers"; longer than a push's CI on two cores) in
# scheduled pipelines only (CI/CD > Schedules, e.g. nightly).
tofir-test:
  image: debian:bookworm   # scripts/install-deps.sh installs Debian packages
  timeout: 3h
  before_script:
    - apt-get update
    - apt-get install -y --no-install-recommends sudo
    - scripts/install-deps.sh
  script:
    - cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
    - cmake --build build --target tofir
    # Headless: tofir test runs each scenario with --no-previews. Keep its exit status, collect
    # the runs that did not pass, then fail the job with that status.
    - status=0; build/app/tofir test assets/tests/clear --junit report.xml --json results.json || status=$?
    - if [ -f results.json ]; then python3 deploy/ci/collect_failed_runs.py results.json failed-runs; fi
    - exit $status
  artifacts:
    when: always
    expire_in: 2 weeks
    paths:
      - report.xml
      - results.json
      - failed-runs/
    reports:
      junit: report.xml

tofir-sanitizers:
  image: debian:bookworm
  timeout: 4h
  rules:
    - if: $CI_PIPELINE_SOURCE == "schedule"
  before_script:
    - apt-get update
    - apt-get install -y --no-install-recommends sudo
    - scripts/install-deps.sh
  script:
    - scripts/sanitize.sh
