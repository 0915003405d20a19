# The MPI build (make MPI=1, compiler/cli/mpi_split.c), built into build/mpi so that the build
# under test stays untouched, run on 3 ranks of this machine: sweep and modes split their
# --vary steps across the ranks and must write exactly the bytes of the one-process tool under
# test ($PORTNET), to a file and to standard output, with more steps than ranks (not a
# multiple of 3), fewer (a rank without a step), none (no --vary); a command that does not
# split (check, and sweep --peak) runs once; a step failing on the last rank fails the run
# (exit 1, its message once, no file). Skipped when mpicc or mpirun is missing (scripts/deps.sh
# installs them, so CI runs it).
command -v mpicc > /dev/null 2>&1 && command -v mpirun > /dev/null 2>&1 ||
	{ echo "mpi: mpicc or mpirun not installed: skipped"; exit 0; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "mpi: $*"; exit 1; }
# the build of the make that runs us (asan's compiler and flags) must not leak into this one:
# make asan's CC and CFLAGS reach us in the environment, and CFLAGS with -fsanitize=address
# would build an MPI tool whose leak check fails on Open MPI's own allocations
env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL -u CC -u CFLAGS make -s -j2 MPI=1 BUILD=build/mpi build/mpi/portnet > "$dir/build" 2>&1 ||
	{ cat "$dir/build"; fail "make MPI=1 BUILD=build/mpi failed"; }
export OMPI_MCA_btl_vader_single_copy_mechanism=none   # containers: no cross-memory attach
mpi() { mpirun --allow-run-as-root --oversubscribe -n 3 build/mpi/portnet "$@"; }
same() {   # same NAME ARGS...: 3 ranks writing a file, against one process
	name=$1
	shift
	"$PORTNET" "$@" > "$dir/$name.one" || fail "$name: the one-process run failed"
	mpi "$@" -o "$dir/$name.csv" 2> "$dir/$name.err" || { cat "$dir/$name.err"; fail "$name: mpirun -n 3 failed"; }
	cmp -s "$dir/$name.one" "$dir/$name.csv" || fail "$name: the file of 3 ranks differs from one process's output"
}
sc=netlists/rwa_isolator_on_spacecraft.pn
same sigma sweep $sc --from d --to acc --freq 1:1000:300 --vary Omega=10Hz:1Hz:19Hz --threads 1
[ "$(wc -l < "$dir/sigma.one")" -eq 3001 ] || fail "sigma: 10 x 300 rows expected"
mpi sweep $sc --from d --to acc --freq 1:1000:300 --vary Omega=10Hz:1Hz:19Hz --threads 1 | cmp -s - "$dir/sigma.one" ||
	fail "sigma: standard output of 3 ranks differs"
same channel sweep tests/golden/data/msd.pn --from F --to acc --channel 1,1 --freq 1:10:50 --vary c=0.4:0.1:0.5
same single sweep tests/golden/data/msd.pn --from F --to acc --sigma-max --freq 1:10:50
same modes modes netlists/rwa_on_spacecraft.pn --vary Omega=10Hz:5Hz:30Hz --format csv
"$PORTNET" modes netlists/rwa_on_spacecraft.pn --vary Omega=10Hz:5Hz:30Hz > "$dir/table.one"
mpi modes netlists/rwa_on_spacecraft.pn --vary Omega=10Hz:5Hz:30Hz | cmp -s - "$dir/table.one" || fail "modes table differs"
"$PORTNET" check tests/golden/data/msd.pn > "$dir/check.one"
mpi check tests/golden/data/msd.pn | cmp -s - "$dir/check.one" || fail "check (not split) must print its report once"
mpi sweep tests/golden/data/msd.pn --from F --to acc --channel 1,1 --freq 3.183098861837907:4:20:lin --vary c=0.4:-0.1:0 \
	-o "$dir/pole.csv" > /dev/null 2> "$dir/pole.err" && fail "a pole at the last step (rank 2) must fail the run"
[ "$(grep -c "lies on a pole of the model (c = 0 N\*s/m)" "$dir/pole.err")" -eq 1 ] ||
	fail "the failing step must be reported once: $(cat "$dir/pole.err")"
[ ! -e "$dir/pole.csv" ] || fail "nothing may be written when a rank fails"
exit 0
