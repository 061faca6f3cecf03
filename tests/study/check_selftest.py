#!/usr/bin/python3
"""benchmarks/study/check.py must fail when there is nothing to check or a row failed.

    check_selftest.py CHECK_PY

Writes results with headers only (every selection empty) and one failed solve, runs check.py
on them and requires exit 1 with the failed checks named. Exits 1 on a check.py that passes.
"""
import os
import subprocess
import sys
import tempfile

files = {
    'fig4.csv': 'status,porosity,growth_end\n',
    'fig5.csv': 'mass_balance,K,perm_porosity,sauter,K_Kozeny_Carman\n',
    'fig9.csv': 'K_star,M_error\n',
    'perm_accuracy.csv': 'packing,solver,tolerance,K_error,status\np1,amg_cg,1e-13,1e-12,failed\n',
    'lattices.csv': 'kind,c,cells,n_pores,K_over_zick_homsy,mass_balance,status\n',
    'dem_dt.csv': 'ratio,status,porosity_change,message\n',
    'viscosity.csv': 'viscosity,fixed_time_step,time_step_safety,status,inflow_z_max,drag_rate,solve_interval,time_step\n',
    'terzaghi.csv': 'case,value,coupled_s,mass_balance,settlement_error,pressure_error\n',
    'hidden.csv': 'mode,status,n_hidden\n',
}
with tempfile.TemporaryDirectory() as d:
    for name, text in files.items():
        with open(os.path.join(d, name), 'w') as f:
            f.write(text)
    r = subprocess.run(['/usr/bin/python3', sys.argv[1], d], capture_output=True, text=True)
    out = r.stdout + r.stderr
    need = ['FAIL fig4: frictionless limit < end of growth (no rows selected)',
            'FAIL perm: every solve succeeded (1 of 1 rows fail, first: packing=p1',
            'FAIL terzaghi: mass balance < 1e-9 (direct) or < the AMG tolerance in every case (no rows selected)',
            'FAIL hidden: loose fines are never hidden (no rows selected)']
    missing = [n for n in need if n not in out]
    if r.returncode != 1 or missing:
        print(f'check.py exited {r.returncode}; missing lines: {missing}\n{out}')
        sys.exit(1)
print('check.py fails on empty selections and failed rows')
