# Packing benchmark (docs/pack_benchmark.md): benchmarks/pack/run.sh drives the `pore2field pack`
# command itself, so the only target here is a convenience one that builds it.
add_custom_target(bench_pack
  COMMENT "benchmarks/pack/run.sh uses $<TARGET_FILE:pore2field>")
add_dependencies(bench_pack pore2field)
