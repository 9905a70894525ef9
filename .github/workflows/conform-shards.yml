# 10^10 conformance cases as a job matrix: 100 shards of 10^8 cases each on lavapipe,
# then one job merges the shard reports into the report of the unsharded run
# (docs/conformance.md, "Sharding"). Run it by hand: Actions -> conform-shards.
name: conform-shards

on:
  workflow_dispatch:
    inputs:
      cases:
        description: random cases in all
        default: "10000000000"
      seed:
        description: seed of the random cases
        default: "1"

jobs:
  shard:
    runs-on: ubuntu-24.04
    timeout-minutes: 360
    strategy:
      fail-fast: false
      matrix:
        # 1..100: GitHub's matrix takes a list, not a range.
        index: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
                21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40,
                41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60,
                61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80,
                81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100]
    steps:
      - uses: actions/checkout@v4
      - run: sudo bash scripts/setup-system.sh
      - run: cargo build --release --quiet --features cli
      - name: conform shard ${{ matrix.index }}/100
        env:
          NODEVICE_SELECT: "1"
          MESA_SHADER_CACHE_DISABLE: "true"
        # A failing shard still uploads its report, so the merge names the worst cases.
        run: |
          ./target/release/phongkit conform --cases ${{ inputs.cases }} --seed ${{ inputs.seed }} \
            --shard ${{ matrix.index }}/100 --report shard-${{ matrix.index }}.json || echo failed > failed
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.index }}
          path: shard-${{ matrix.index }}.json

  merge:
    needs: shard
    if: always()
    runs-on: ubuntu-24.04
    steps:
      - uses: actions/checkout@v4
      - run: cargo build --release --quiet --features cli
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
          merge-multiple: true
      - name: merge (exit 1 when any case failed, 2 when a shard is missing)
        run: ./target/release/phongkit conform merge shard-*.json --report conform.json
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: conform-report
          path: conform.json
