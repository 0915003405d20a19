export --format json -o tests/errors/hostile_o_is_netlist.pn
