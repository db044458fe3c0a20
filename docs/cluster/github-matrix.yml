# A CI matrix (GitHub Actions): one job per shard uploads its files, a last job merges them.
name: sweep
on: workflow_dispatch
jobs:
  shard:
    runs-on: ubuntu-latest
    strategy:
      matrix:
        index: [0, 1, 2, 3]
    steps:
      - uses: actions/checkout@v4
      - run: cargo run --release -- sweep -s paper-slope --vary 'controller.k[*]=lin:20:200:20' --vary 'controller.lambda[*]=log:0.1:2:20' --shard ${{ matrix.index }}/4 --out sweep
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.index }}
          path: sweep/
  merge:
    needs: shard
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with:
          path: sweep
          merge-multiple: true
      - run: cargo run --release -- sweep-merge sweep
      - uses: actions/upload-artifact@v4
        with:
          name: sweep
          path: sweep/
