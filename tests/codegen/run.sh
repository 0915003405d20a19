#!/bin/sh
# tests/codegen/run.sh BUILD [--update] — the C emitter, end to end (docs/CODEGEN.md).
#
#  1. golden text: emit-c on tests/codegen/small.pn must give small.h.expected and
#     small.c.expected exactly (--update rewrites them: read the diff before committing);
#  2. for each paper netlist (and small.pn): emit, compile the generated .c with gcc and with
#     clang under -std=c99 -Wall -Wextra -Werror -pedantic, and as C++ with g++, link
#     driver.c (built with the project's flags against libpncompiler/libportnet) with each
#     object and run it at the netlist's values and at other values of Omega (emit-c's range
#     0 to 100 Hz: its ends, its middle and 10 Hz); it checks matrices (entry by entry, and
#     also against portnet export --format json), derivatives, the frequency
#     response (also against portnet sweep's CSV) and discretize (the tolerances and why:
#     driver.c and docs/CODEGEN.md);
#  3. refusals: a runtime param that is not affine (an inverse, a square however small
#     against its matrix), two whose product appears, an unknown one, a range that is wrong,
#     a bad NAME, no -o; a failed run leaves the previous NAME.h in place; acceptances: an
#     affine param with noisy tiny entries, a stated range recorded in the header;
#  4. examples/harmonic.c against tests/codegen/harmonic.expected (numbers to rtol 1e-9);
#  5. the template of the evaluation code, compiler/templates/evaluation.c, on its own: as it
#     is and with its placeholder name replaced, with gcc, clang and g++ as in 2; and
#     scripts/embed.sh refusing a template it would embed wrongly;
#  6. the FMU (emit-fmu), single precision (emit-c --type float) and cppcheck's MISRA C:2012
#     addon against the deviations docs/CODEGEN.md lists, in their sections below.
# Prints one line per failure, "codegen: N checks, M failed" at the end; exit 1 on failure.
BUILD=${1:-build}
UPDATE=${2:-}
PORTNET=$BUILD/portnet
OUT=$BUILD/codegen
# The driver is built like the tree it links (the Makefile exports these; under make asan
# they carry the sanitizers, which then also go into the clang build of the generated code).
CC=${CODEGEN_CC:-cc}
CFLAGS=${CODEGEN_CFLAGS:--O2 -g}
LDLIBS=${CODEGEN_LDLIBS:--lslicot -llapacke -llapack -lblas -lm}
STRICT="-std=c99 -Wall -Wextra -Werror -pedantic -O2"
SANITIZE=
case $CFLAGS in *-fsanitize*) SANITIZE=$CFLAGS;; esac
export LC_ALL=C
rm -rf "$OUT"
mkdir -p "$OUT"
# Each job below runs in the background (they are independent; two at a time keep a
# two-core machine busy) and tallies into its own file: a line "ok" per check passed, a
# line "FAIL ..." per check failed, followed by what explains it.
TALLY=$OUT/tally
pass() { echo ok >> "$TALLY"; }
fail() { echo "FAIL codegen: $*" >> "$TALLY"; }
# job NAME COMMAND...: COMMAND in the background, its stdout and stderr after its tally
job() {
	name=$1
	shift
	( TALLY=$OUT/tally.$name; "$@" >> "$OUT/tally.$name" 2>&1 ) &
}

# ---- 1. golden text --------------------------------------------------------------------------
golden() {
	"$PORTNET" emit-c tests/codegen/small.pn -o "$OUT/small" --runtime-param Omega > /dev/null || { fail "emit-c small.pn"; return; }
	for ext in h c; do
		expected=tests/codegen/small.$ext.expected
		if [ "$UPDATE" = --update ]; then cp "$OUT/small.$ext" "$expected"; fi
		if diff -u "$expected" "$OUT/small.$ext" > "$OUT/small.$ext.diff"; then pass; else
			fail "generated small.$ext differs from $expected:"; head -40 "$OUT/small.$ext.diff"
		fi
	done
}

# ---- 2. generate, compile, drive -------------------------------------------------------------
PROJECT_FLAGS="-std=c11 -D_POSIX_C_SOURCE=200809L $CFLAGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes"
LIBS="$BUILD/libpncompiler.a $BUILD/libportnet.a $LDLIBS -lpthread"
driver_object() {
	$CC $PROJECT_FLAGS -Iruntime -Icompiler -Itests/codegen -c tests/codegen/driver.c -o "$OUT/driver.o"
}

# model NETLIST NAME PARAM|- IN OUT zoh|tustin VALUE...: emitted with --dt 1ms (PARAM live
# over 0 to 100 Hz), the discrete model by that method
model() {
	netlist=$1 name=$2 param=$3 in=$4 out=$5 method=$6
	shift 6
	upper=$(echo "$name" | tr a-z A-Z)
	runtime= define="-DCG_DT -DCG_RANGE_LO=0 -DCG_RANGE_HI=628.31853071795865"
	# the range the driver's values span (0 to 100 of the param's declared unit, Hz for Omega)
	[ "$param" != - ] && runtime="--runtime-param $param=0:100" define="$define -DCG_PARAM=$param"
	tustin=0
	[ "$method" = tustin ] && tustin=1
	"$PORTNET" emit-c "$netlist" -o "$OUT/$name" $runtime --dt 1ms --discrete "$method" > /dev/null ||
		{ fail "emit-c $netlist"; return; }
	gcc $STRICT -c "$OUT/$name.c" -o "$OUT/$name.gcc.o" || { fail "gcc $name.c"; return; }
	clang $STRICT $SANITIZE -c "$OUT/$name.c" -o "$OUT/$name.clang.o" || { fail "clang $name.c"; return; }
	for std in c++11 c++20; do
		g++ -x c++ -std=$std -Wall -Wextra -Werror -pedantic -fsyntax-only "$OUT/$name.c" ||
			{ fail "g++ -x c++ -std=$std $name.c"; return; }
	done
	$CC $PROJECT_FLAGS -Itests/codegen -I"$OUT" -DCG_NAME="$name" -DCG_UPPER="$upper" $define -DCG_TUSTIN=$tustin -include "$name.h" \
		-c tests/codegen/glue.c -o "$OUT/$name.glue.o" || { fail "glue for $name"; return; }
	pass
	stack "$name"
	mkdir -p "$OUT/$name.sweep"
	for v in default "$@"; do
		ov=
		[ "$v" != default ] && ov="--param $param=$v"
		"$PORTNET" sweep "$netlist" --from "$in" --to "$out" --freq 10:2000:200:lin --sigma $ov \
			-o "$OUT/$name.sweep/sigma.$v.csv" || { fail "portnet sweep $netlist $ov"; return; }
		"$PORTNET" export "$netlist" --format json $ov -o "$OUT/$name.sweep/export.$v.json" ||
			{ fail "portnet export $netlist $ov"; return; }
	done
	# every value with the gcc object; the netlist's values with the clang one (the same
	# source, so only what the compiler can change: constants read back, the arithmetic)
	for compiler in gcc clang; do
		$CC $CFLAGS -o "$OUT/driver_$name.$compiler" "$OUT/driver.o" "$OUT/$name.glue.o" "$OUT/$name.$compiler.o" $LIBS ||
			{ fail "linking the driver for $name"; return; }
		[ $compiler = clang ] && set --
		log=$OUT/$name.$compiler.log
		"$OUT/driver_$name.$compiler" "$netlist" -s "$in,$out,$OUT/$name.sweep" "$@" > "$log"
		status=$?
		sed -n "s/^ok .*/ok/p; s/^FAIL /FAIL codegen: $name ($compiler) /p" "$log" >> "$TALLY"
		[ $status -eq 0 ] || grep -q '^FAIL' "$log" || fail "driver for $name ($compiler) exited $status"
	done
}

# ---- stack: what the header states against gcc's and clang's -fstack-usage --------------------
# stack NAME: each function's frame plus the frames of every static helper it may call (a
# bound on its deepest chain) must not exceed the header's figure, at -O0 and -O2.
stack() {
	name=$1
	stated=$(sed -n '/Stack, in bytes/,/^ \* - A NULL/p' "$OUT/$name.h" | tr -d '\n*' | tr -s ' ')
	for cc in "gcc -O0" "gcc -O2" "clang -O2"; do
		( cd "$OUT" && $cc -std=c99 -fstack-usage -c "$name.c" -o "$name.stack.o" && rm "$name.stack.o" ) || { fail "$cc -fstack-usage $name.c"; return; }
		awk -v name="$name" -v stated="$stated" -v cc="$cc" -F'\t' '
			{ split($1, a, ":"); f = a[length(a)]; frame[f] = $2 }
			function limit(what,   i, n, w) { n = split(stated, w, /[ ,;()]+/)
				for (i = 1; i < n; i++) if (w[i] == what) return w[i + 1] + 0; return -1 }
			function check(fn, what, helpers,   total, n, h, i, l) {
				if (!((name "_" fn) in frame)) return
				total = frame[name "_" fn]; n = split(helpers, h, " ")
				for (i = 1; i <= n; i++) total += frame[h[i]] + 0
				l = limit(what)
				if (l < 0) { printf "FAIL codegen: %s.h states no stack for %s\n", name, what; bad = 1; return }
				if (total > l) { printf "FAIL codegen: %s %s_%s takes %d bytes of stack, %s.h says %d\n", cc, name, fn, total, name, l; bad = 1 }
			}
			END {
				check("derivatives", "derivatives", "weights row_times")
				check("step_rk4", "step_rk4", name "_derivatives weights row_times")
				check("discretize", "discretize", name "_matrices zero scatter weights balance balancing_factor norm1 exponential pade13 multiply combine solve pivot_row swap_rows square magnitude is_finite")
				check("step", "step", "fit_checked fit_value fit_all polynomials fitted product")
				check("matrices", "others", "weights zero scatter")
				check("discrete_matrices", "discrete_matrices", "fit_checked fit_value polynomials fitted place_all place")
				if (!bad) print "ok"
			}' "$OUT/$name.stack.su" >> "$TALLY"
	done
}

# ---- 3. refusals -----------------------------------------------------------------------------
# refuse STATUS EXPECTED-TEXT-OR-- ARGS...: portnet's exit status, and its stderr exactly
refuse() {
	status=$1 expected=$2
	shift 2
	actual=$("$PORTNET" "$@" 2>&1 >/dev/null)
	got=$?
	if [ $got -ne "$status" ]; then fail "portnet $* exited $got, not $status"; return; fi
	if [ "$expected" != - ] && [ "$actual" != "$(cat "$expected")" ]; then
		fail "portnet $*: stderr differs from $expected"
		printf '%s\n' "$actual" | diff "$expected" - | head -10
		return
	fi
	pass
}

# accept STDOUT-START ARGS...: portnet exits 0 and its stdout starts with STDOUT-START
accept() {
	expected=$1
	shift
	actual=$("$PORTNET" "$@" 2>&1)
	case $actual in
	"$expected"*) pass;;
	*) fail "portnet $*: $actual";;
	esac
}

refusals() {
	refuse 1 tests/codegen/not_affine.expected emit-c tests/codegen/small.pn -o "$OUT/x" --runtime-param J_rock
	refuse 1 tests/codegen/cross_term.expected emit-c tests/codegen/small.pn -o "$OUT/x" \
		--runtime-param Omega --runtime-param k_rock
	refuse 1 tests/codegen/unknown_param.expected emit-c tests/codegen/small.pn -o "$OUT/x" --runtime-param omega
	# entry by entry (issue 12): w_des enters pointing.pn's A as w_des^2 (2.5e-7 against A's
	# 1.7e8); a tilt stiffness that enters squared, 1e-15 of its matrices' largest entries
	refuse 1 tests/codegen/w_des.expected emit-c netlists/pointing.pn -o "$OUT/x" --runtime-param w_des \
		--param w_des=5e-4rad/s
	refuse 1 tests/codegen/squared_stiffness.expected emit-c tests/codegen/squared_stiffness.pn -o "$OUT/x" \
		--runtime-param k_tilt
	# z_des enters kd affinely; its entries of 1e-17, cancellation residue, pass on their
	# measured noise; Omega over a stated range
	accept "z_des: affine over 0.35 to 1.05 (the default range" emit-c netlists/pointing.pn -o "$OUT/zdes" \
		--runtime-param z_des
	accept "Omega: affine over 0 Hz to 100 Hz" emit-c netlists/pointing.pn -o "$OUT/omega" --runtime-param Omega=0:100Hz
	grep -q '^#define OMEGA_MAX_Omega 628.31853071795865$' "$OUT/omega.h" || fail "omega.h does not record the range"
	# the range: outside p0, the wrong unit (exit 1); its shape, MIN >= MAX, nan (exit 2)
	refuse 1 tests/codegen/range_outside.expected emit-c tests/codegen/small.pn -o "$OUT/x" --runtime-param Omega=60:100
	refuse 1 - emit-c tests/codegen/small.pn -o "$OUT/x" --runtime-param Omega=0:1kg
	for bad in Omega=100:0 Omega=0:50:100 Omega=: Omega=0:nan Omega=; do
		refuse 2 - emit-c tests/codegen/small.pn -o "$OUT/x" --runtime-param $bad
	done
	refuse 2 - emit-c tests/codegen/small.pn -o "$OUT/int" --runtime-param Omega
	refuse 2 - emit-c tests/codegen/small.pn -o "$OUT/2small"
	refuse 2 - emit-c tests/codegen/small.pn
	# --dt: a time with its unit, > 0 and finite; --discrete zoh|tustin, with --dt only
	for dt in 0s -1ms 1 nan 1e400s 1kg ms; do
		refuse 2 - emit-c tests/codegen/small.pn -o "$OUT/x" --dt "$dt"
	done
	refuse 2 - emit-c tests/codegen/small.pn -o "$OUT/x" --dt 1ms --discrete foh
	refuse 2 - emit-c tests/codegen/small.pn -o "$OUT/x" --discrete tustin
	[ -e "$OUT/x.h" ] || [ -e "$OUT/x.c" ] && fail "a refused emit-c wrote files"
	# both or neither: NAME.c cannot be written (a directory), so the old NAME.h stays
	mkdir -p "$OUT/atomic/pair.c/x"
	echo old > "$OUT/atomic/pair.h"
	refuse 1 - emit-c tests/codegen/small.pn -o "$OUT/atomic/pair"
	if [ "$(cat "$OUT/atomic/pair.h")" = old ] && [ "$(ls "$OUT/atomic")" = "pair.c
pair.h" ]; then pass; else fail "a failed emit-c changed pair.h or left files: $(ls "$OUT/atomic")"; fi
}

# ---- 4. the example --------------------------------------------------------------------------
# Every whitespace-separated token equal, numbers to relative 1e-9.
same_numbers() {
	awk 'NR == FNR { want[FNR] = $0; n = FNR; next }
	     { got = FNR; k = split(want[FNR], a); if (split($0, b) != k) bad = 1
	       for (i = 1; i <= k; i++) {
	           if (a[i] == b[i]) continue
	           if (a[i] !~ /^[-+0-9.eE]+$/ || b[i] !~ /^[-+0-9.eE]+$/) { bad = 1; continue }
	           d = a[i] - b[i]; if (d < 0) d = -d; s = a[i] < 0 ? -a[i] : a[i]
	           if (d > 1e-9 * s) bad = 1 } }
	     END { exit bad || got != n }' "$1" "$2"
}

example() {
	"$PORTNET" emit-c netlists/rwa_isolator_on_spacecraft.pn -o "$OUT/rwa_sc" --runtime-param Omega > /dev/null ||
		{ fail "emit-c for the example"; return; }
	gcc $STRICT -I"$OUT" examples/harmonic.c "$OUT/rwa_sc.c" -lm -o "$OUT/harmonic" || { fail "building examples/harmonic.c"; return; }
	"$OUT/harmonic" > "$OUT/harmonic.out" || { fail "examples/harmonic failed"; return; }
	if [ "$UPDATE" = --update ]; then cp "$OUT/harmonic.out" tests/codegen/harmonic.expected; fi
	if same_numbers tests/codegen/harmonic.expected "$OUT/harmonic.out"; then pass; else
		fail "examples/harmonic output differs from tests/codegen/harmonic.expected:"
		diff tests/codegen/harmonic.expected "$OUT/harmonic.out"
	fi
	# examples/host_1khz.c, the 20-line host of the discrete model with the wheel speed
	# moving every step, against the same run through a fresh rwa_sc_discretize at each step
	mkdir -p "$OUT/host"
	"$PORTNET" emit-c netlists/rwa_isolator_on_spacecraft.pn -o "$OUT/host/rwa_sc" --runtime-param Omega=0:100 --dt 1ms > /dev/null ||
		{ fail "emit-c --dt for examples/host_1khz.c"; return; }
	for program in examples/host_1khz.c tests/codegen/host_reference.c; do
		out=$OUT/host/$(basename "$program" .c)
		gcc $STRICT -I"$OUT/host" "$program" "$OUT/host/rwa_sc.c" -lm -o "$out" && "$out" > "$out.out" ||
			{ fail "building or running $program"; return; }
	done
	if same_numbers "$OUT/host/host_reference.out" "$OUT/host/host_1khz.out" && grep -q '^peak |acc.rx| [1-9]' "$OUT/host/host_1khz.out"; then pass; else
		fail "examples/host_1khz.c and tests/codegen/host_reference.c differ:"
		cat "$OUT/host/host_1khz.out" "$OUT/host/host_reference.out"
	fi
}

# ---- the FMU --------------------------------------------------------------------------------
# emit-fmu of the paper's 42-state model: the zip tested by unzip (its CRCs), modelDescription.xml
# well-formed (xmllint) and checked against the rules of FMI 2.0 section 2.2 that its schema
# cannot state (fmu_xml), and tests/codegen/fmu_host.c, an FMI 2.0 importer written from the
# standard, driving it against emit-c --dt. The shared library is built by gcc and by clang
# (clang once compiled the wrapper's old GUID loop, which read past a shorter GUID, into one
# that ran off the end of memory); under make asan by clang with the sanitizers, the host too,
# so an out-of-bounds read or undefined behaviour inside the FMU fails here.
fmu_xml() {
	xml=$1
	q() { xmllint --xpath "$1" "$xml"; }
	nvars=$(q 'count(//ModelVariables/ScalarVariable)') || { fail "xmllint: $xml is not well-formed"; return; }
	# 42 states, 42 derivatives, 6 inputs, 6 outputs, Omega
	[ "$nvars" = 97 ] || fail "modelDescription.xml: $nvars variables, want 97"
	[ "$(q 'count(//ScalarVariable[@causality="output"]/Real[@unit])')" = 6 ] || fail "modelDescription.xml: an output without a unit"
	[ "$(q 'count(//ScalarVariable[@name="Omega"][@causality="parameter"][@variability="tunable"]/Real[@unit="rad/s"])')" = 1 ] ||
		fail "modelDescription.xml: Omega is not a tunable parameter in rad/s"
	# every input has a start value (2.2.7); every unit used is defined (2.2.2)
	[ "$(q 'count(//ScalarVariable[@causality="input"]/Real[not(@start)])')" = 0 ] || fail "modelDescription.xml: an input without start"
	[ "$(q 'count(//Real[@unit][not(@unit = //UnitDefinitions/Unit/@name)])')" = 0 ] || fail "modelDescription.xml: an undefined unit"
	# names and value references unique (2.2.7)
	[ "$(q '//ScalarVariable/@name' | sort | uniq -d | wc -l)" = 0 ] || fail "modelDescription.xml: a name twice"
	[ "$(q '//ScalarVariable/@valueReference' | sort | uniq -d | wc -l)" = 0 ] || fail "modelDescription.xml: a value reference twice"
	# Outputs: exactly the outputs, by index, in order; Derivatives: every Real@derivative
	# variable, each pointing at a state (1-based index); InitialUnknowns ascending (2.2.8)
	awk -v xml="$xml" 'BEGIN { RS = "<"; n = 0 }
		/^ScalarVariable / { n++; c = $0; sub(/.*causality="/, "", c); sub(/".*/, "", c); causality[n] = c
			nm = $0; sub(/.*name="/, "", nm); sub(/".*/, "", nm); name[n] = nm }
		/^Real .*derivative="/ { d = $0; sub(/.*derivative="/, "", d); sub(/".*/, "", d); derivative[n] = d + 0 }
		/^Outputs/ { list = "out" } /^Derivatives/ { list = "der" } /^InitialUnknowns/ { list = "init" }
		/^Unknown / { i = $0; sub(/.*index="/, "", i); sub(/".*/, "", i); i += 0
			if (list == "out") outs[++no] = i; else if (list == "der") ders[++nd] = i
			else { if (i <= last) { print "InitialUnknowns not ascending at " i; bad = 1 } last = i } }
		END { k = 0
			for (v = 1; v <= n; v++) if (causality[v] == "output") { k++; if (outs[k] != v) { print "Outputs lists " outs[k] " where output " v; bad = 1 } }
			if (k != no) { print "Outputs has " no " entries, there are " k " outputs"; bad = 1 }
			k = 0
			for (v = 1; v <= n; v++) if (v in derivative) { k++; s = derivative[v]
				if (ders[k] != v) { print "Derivatives lists " ders[k] " where derivative " v; bad = 1 }
				if (s < 1 || s > n || causality[s] != "local" || name[v] != "der(" name[s] ")") { print "variable " v " is the derivative of " s ", not a state of its name"; bad = 1 } }
			if (k != nd || k != 42) { print "Derivatives has " nd " entries for " k " derivatives (want 42)"; bad = 1 }
			exit bad }' "$xml" > "$OUT/fmu/structure.log" ||
		{ fail "modelDescription.xml breaks FMI 2.0 section 2.2:"; cat "$OUT/fmu/structure.log"; return; }
	pass
}

# fmu_run TAG COMPILER HOST-COMPILER: the FMU built by COMPILER, driven by a host HOST-COMPILER builds
fmu_run() {
	tag=$1 fmucc=$2 hostcc=$3
	dir=$OUT/fmu/$tag
	mkdir -p "$dir/unpacked"
	CC=$fmucc "$PORTNET" emit-fmu netlists/rwa_isolator_on_spacecraft.pn -o "$dir/rwa_sc.fmu" --dt 1ms \
		--runtime-param Omega=0:100 > /dev/null || { fail "emit-fmu (CC=$fmucc)"; return; }
	unzip -tq "$dir/rwa_sc.fmu" > "$dir/unzip.log" 2>&1 && (cd "$dir/unpacked" && unzip -q ../rwa_sc.fmu) ||
		{ fail "unzip -t rwa_sc.fmu: $(cat "$dir/unzip.log")"; return; }
	[ "$tag" = gcc ] || [ "$tag" = asan ] && fmu_xml "$dir/unpacked/modelDescription.xml"
	$hostcc $STRICT -D_POSIX_C_SOURCE=200809L -I"$OUT/fmu" -I"$dir/unpacked/sources" tests/codegen/fmu_host.c \
		"$OUT/fmu/ref.c" -ldl -lm -o "$dir/fmu_host" || { fail "building tests/codegen/fmu_host.c ($tag)"; return; }
	"$dir/fmu_host" "$dir/unpacked" > "$dir/host.log" 2>&1
	status=$?
	sed -n "s/^ok .*/ok/p; s/^FAIL /FAIL codegen: ($tag) /p" "$dir/host.log" >> "$TALLY"
	[ $status -eq 0 ] || grep -q '^FAIL' "$dir/host.log" || fail "fmu_host ($tag) exited $status: $(cat "$dir/host.log")"
}

fmu() {
	rm -rf "$OUT/fmu" && mkdir -p "$OUT/fmu"
	"$PORTNET" emit-c netlists/rwa_isolator_on_spacecraft.pn -o "$OUT/fmu/ref" --dt 1ms --runtime-param Omega=0:100 > /dev/null ||
		{ fail "emit-c for the FMU's reference"; return; }
	if [ -n "$SANITIZE" ]; then
		fmu_run asan "clang $SANITIZE" "clang $SANITIZE"
	else
		fmu_run gcc gcc gcc
		fmu_run clang clang gcc
	fi
	# the GUID follows the options: another step, another GUID
	CC=gcc "$PORTNET" emit-fmu netlists/rwa_isolator_on_spacecraft.pn -o "$OUT/fmu/dt2.fmu" --dt 2ms \
		--runtime-param Omega=0:100 > /dev/null && unzip -p "$OUT/fmu/dt2.fmu" modelDescription.xml > "$OUT/fmu/dt2.xml" ||
		{ fail "emit-fmu --dt 2ms"; return; }
	tag=gcc; [ -n "$SANITIZE" ] && tag=asan
	g1=$(xmllint --xpath 'string(/fmiModelDescription/@guid)' "$OUT/fmu/$tag/unpacked/modelDescription.xml")
	g2=$(xmllint --xpath 'string(/fmiModelDescription/@guid)' "$OUT/fmu/dt2.xml")
	if [ -n "$g1" ] && [ "$g1" != "$g2" ]; then pass; else fail "emit-fmu --dt 1ms and --dt 2ms: one GUID $g1"; fi
	# refusals: no --dt; a name that is not NAME.fmu; Tustin
	refuse 2 - emit-fmu netlists/rwa.pn -o "$OUT/fmu/x.fmu"
	refuse 2 - emit-fmu netlists/rwa.pn -o "$OUT/fmu/x.zip" --dt 1ms
	refuse 2 - emit-fmu netlists/rwa.pn -o "$OUT/fmu/x.fmu" --dt 1ms --discrete tustin
	[ -e "$OUT/fmu/x.fmu" ] && fail "a refused emit-fmu wrote x.fmu"
}

# ---- single precision -------------------------------------------------------------------------
# float_model NETLIST PARAM|-: emit-c --type float and the same in double, --dt 1ms (PARAM live
# over 0 to 100 Hz); the float pair compiled with gcc and clang under the strict flags and
# -Wdouble-promotion -Wfloat-conversion (no arithmetic may be promoted to double), as C++20;
# tests/codegen/float_check.c checks it against the double one (docs/CODEGEN.md).
FLOAT_STRICT="$STRICT -Wdouble-promotion -Wfloat-conversion"
float_model() {
	netlist=$1 param=$2 compilers=$3
	dir=$OUT/float/$(basename "$netlist" .pn)
	mkdir -p "$dir"
	runtime= define=
	[ "$param" != - ] && runtime="--runtime-param $param=0:100" define="-DCG_PARAM=$param -DCG_OTHER=314.0"
	"$PORTNET" emit-c "$netlist" -o "$dir/fd" $runtime --dt 1ms > /dev/null &&
		"$PORTNET" emit-c "$netlist" -o "$dir/ff" $runtime --dt 1ms --type float > /dev/null ||
		{ fail "emit-c --type float $netlist"; return; }
	grep -q '^#define FF_FLOAT_ERROR ' "$dir/ff.h" && grep -q '^ \* Single precision (emit-c --type float)' "$dir/ff.h" ||
		{ fail "ff.h of $netlist states no float error"; return; }
	for cc in $compilers; do
		$cc $FLOAT_STRICT $SANITIZE -c "$dir/ff.c" -o "$dir/ff.$cc.o" || { fail "$cc --type float $netlist"; return; }
	done
	g++ -x c++ -std=c++20 -Wall -Wextra -Werror -pedantic -Wdouble-promotion -fsyntax-only "$dir/ff.c" ||
		{ fail "g++ -std=c++20 --type float $netlist"; return; }
	for cc in $compilers; do
		$cc $STRICT $SANITIZE -I"$dir" $define tests/codegen/float_check.c "$dir/fd.c" "$dir/ff.c" -lm -o "$dir/check.$cc" ||
			{ fail "building float_check for $netlist ($cc)"; return; }
		"$dir/check.$cc" > "$dir/check.$cc.log"
		status=$?
		sed -n "s/^ok .*/ok/p; s/^FAIL /FAIL codegen: $(basename "$netlist" .pn) ($cc) /p" "$dir/check.$cc.log" >> "$TALLY"
		[ $status -eq 0 ] || grep -q '^FAIL' "$dir/check.$cc.log" || fail "float_check for $netlist ($cc) exited $status"
	done
	pass
}

single_precision() {
	float_model netlists/rwa_isolator_on_spacecraft.pn Omega "gcc clang"
	for n in rwa rwa_isolator rwa_on_spacecraft; do
		float_model netlists/$n.pn Omega gcc
	done
	float_model netlists/spacecraft.pn - gcc
	# without --dt, Tustin, and a float that cannot hold a value: refused
	"$PORTNET" emit-c tests/codegen/small.pn -o "$OUT/float/small" --type float > /dev/null &&
		gcc $FLOAT_STRICT -c "$OUT/float/small.c" -o "$OUT/float/small.o" || fail "emit-c small.pn --type float without --dt"
	grep -q 'FLOAT_ERROR ' "$OUT/float/small.h" && fail "small.h without --dt states a step error"
	"$PORTNET" emit-c netlists/rwa.pn -o "$OUT/float/tustin" --dt 1ms --discrete tustin --type float > /dev/null &&
		gcc $FLOAT_STRICT -c "$OUT/float/tustin.c" -o "$OUT/float/tustin.o" || fail "emit-c rwa.pn --type float --discrete tustin"
	refuse 2 - emit-c tests/codegen/small.pn -o "$OUT/x" --type single
	refuse 1 - emit-c tests/codegen/small.pn -o "$OUT/x" --type float --param k_rock=1e40
}

# ---- MISRA C:2012 ------------------------------------------------------------------------------
# cppcheck's MISRA addon on emit-c's output for small.pn, in four forms (the runtime parameter
# live with --dt: the fit; --dt without it: the fixed S; no --dt; --type float): every finding
# must be a deviation that docs/CODEGEN.md lists ("MISRA", the table between its
# misra-deviations markers: rule, and a regular expression the finding's "FILE: source line"
# must match, NAME standing for the generated name). First a snippet that breaks rule 15.6
# must be reported, so an addon that runs but finds nothing fails too. small.pn, not the
# 42-state model: cppcheck takes about 2 s of CPU here and over 20 min there (docs/CODEGEN.md).
misra() {
	command -v cppcheck > /dev/null 2>&1 || { echo "codegen: cppcheck not installed: the MISRA check skipped"; return; }
	dir=$OUT/misra
	mkdir -p "$dir"
	printf 'int f(int x);\nint f(int x)\n{\n\tint y = 0;\n\tif (x > 0)\n\t\ty = 1;\n\treturn y;\n}\n' > "$dir/bad.c"
	cppcheck --addon=misra --std=c99 --quiet --template='{file}|{line}|{id}' "$dir/bad.c" 2> "$dir/bad.txt"
	grep -q '|misra-c2012-15.6$' "$dir/bad.txt" || { fail "cppcheck --addon=misra does not report rule 15.6 in a snippet that breaks it: $(cat "$dir/bad.txt")"; return; }
	sed -n '/<!-- misra-deviations -->/,/<!-- \/misra-deviations -->/p' docs/CODEGEN.md |
		awk -F'|' '/^\| [0-9]/ { rule = $2; gsub(/ /, "", rule); re = $4; sub(/^ *`/, "", re); sub(/` *$/, "", re); print rule "\t" re }' \
		> "$dir/deviations.tsv"
	[ -s "$dir/deviations.tsv" ] || { fail "docs/CODEGEN.md has no misra-deviations table"; return; }
	for form in "live --runtime-param Omega --dt 1ms" "fixed --dt 1ms" "continuous" "single --runtime-param Omega --dt 1ms --type float"; do
		set -- $form
		name=misra_$1
		shift
		"$PORTNET" emit-c tests/codegen/small.pn -o "$dir/$name" "$@" > /dev/null || { fail "emit-c small.pn $*"; continue; }
		( cd "$dir" && cppcheck --addon=misra --std=c99 --quiet --template='{file}|{line}|{id}' "$name.c" 2> "$name.txt" )
		grep -c '|misra-c2012-' "$dir/$name.txt" > "$dir/$name.count"
		# each finding: its rule, and "FILE: source line" against the rule's patterns
		awk -F'|' -v name="$name" -v dir="$dir" -v tsv="$dir/deviations.tsv" '
			BEGIN { while ((getline line < tsv) > 0) { split(line, f, "\t"); n++; rule[n] = f[1]; gsub(/NAME/, name, f[2]); re[n] = f[2] } }
			$3 ~ /^misra-c2012-/ { r = $3; sub(/^misra-c2012-/, "", r); file = $1; sub(/.*\//, "", file)
				text = ""; k = 0; while ((getline l < (dir "/" file)) > 0) if (++k == $2) { text = l; break }
				close(dir "/" file)
				what = file ": " text; ok = 0
				for (i = 1; i <= n; i++) if (rule[i] == r && what ~ re[i]) ok = 1
				if (!ok) { printf "FAIL codegen: MISRA C:2012 rule %s in %s:%s, not a listed deviation: %s\n", r, file, $2, text; bad = 1 } }
			$3 !~ /^misra-c2012-/ && $3 != "" { printf "FAIL codegen: cppcheck on %s: %s\n", name, $0; bad = 1 }
			END { if (!bad) print "ok" }' "$dir/$name.txt" >> "$TALLY"
	done
}

# ---- 5. the template ------------------------------------------------------------------------
TEMPLATE=compiler/templates/evaluation.c STEP_TEMPLATE=compiler/templates/step.c
template() {
	# the substitution emit-c makes (scripts/embed.sh, then put_template in emit_c.c)
	sed 's/pnmodel/sample/g; s/PNMODEL/SAMPLE/g' "$TEMPLATE" > "$OUT/template_sample.c"
	for source in "$TEMPLATE" "$OUT/template_sample.c"; do
		gcc $STRICT -c "$source" -o "$OUT/template.gcc.o" || { fail "gcc $source"; continue; }
		clang $STRICT -c "$source" -o "$OUT/template.clang.o" || { fail "clang $source"; continue; }
		g++ -x c++ -std=c++11 -Wall -Wextra -Werror -pedantic -fsyntax-only "$source" ||
			{ fail "g++ -x c++ $source"; continue; }
		pass
	done
	nm "$OUT/template.gcc.o" | grep -q ' T sample_discretize$' || fail "template_sample.c defines no sample_discretize"
	# the discrete model's template, in each of the three forms S takes
	for form in "-DSTEP_FIT=1" "-DSTEP_FIT=0 -DSTEP_SPARSE=0" "-DSTEP_FIT=0 -DSTEP_SPARSE=1"; do
		gcc $STRICT $form -c "$STEP_TEMPLATE" -o "$OUT/step.gcc.o" && clang $STRICT $form -c "$STEP_TEMPLATE" -o "$OUT/step.clang.o" &&
			g++ -x c++ -std=c++20 -Wall -Wextra -Werror -pedantic $form -fsyntax-only "$STEP_TEMPLATE" && pass ||
			fail "$STEP_TEMPLATE $form does not compile cleanly"
	done
	# with --dt, what follows the evaluation code is the step template below its marker
	"$PORTNET" emit-c tests/codegen/small.pn -o "$OUT/sample_dt" --dt 1ms || { fail "emit-c small.pn -o sample_dt --dt 1ms"; return; }
	sed 's/pnmodel/sample_dt/g; s/PNMODEL/SAMPLE_DT/g; 1,/^\/\* ==== emit-c copies/d' "$STEP_TEMPLATE" > "$OUT/step_sample.body"
	steplines=$(wc -l < "$OUT/step_sample.body")
	if tail -n "$steplines" "$OUT/sample_dt.c" | cmp -s - "$OUT/step_sample.body"; then pass; else
		fail "the end of sample_dt.c is not the $steplines lines of $STEP_TEMPLATE below its marker"
	fi
	# what emit-c writes after the tables is the template below its marker, line for line
	"$PORTNET" emit-c tests/codegen/small.pn -o "$OUT/sample" || { fail "emit-c small.pn -o sample"; return; }
	sed '1,/^\/\* ==== emit-c copies/d' "$OUT/template_sample.c" > "$OUT/template_sample.body"
	lines=$(wc -l < "$OUT/template_sample.body")
	if [ "$lines" -gt 300 ] && tail -n "$lines" "$OUT/sample.c" | cmp -s - "$OUT/template_sample.body"; then pass; else
		fail "the end of sample.c is not the $lines lines of $TEMPLATE below its marker"
		tail -n "$lines" "$OUT/sample.c" | diff - "$OUT/template_sample.body" | head -10
	fi
	# what embed.sh must refuse: no marker, a '$' below it, a byte outside printable ASCII
	marker=$(grep -F '/* ==== emit-c copies' "$TEMPLATE")
	printf 'int x;\n' > "$OUT/embed_nomarker.c"
	printf '%s\nint $x;\n' "$marker" > "$OUT/embed_dollar.c"
	printf '%s\n/* \303\251 */\n' "$marker" > "$OUT/embed_utf8.c"
	for bad in nomarker dollar utf8; do
		if sh scripts/embed.sh "$OUT/embed_$bad.c" t > /dev/null 2> "$OUT/embed_$bad.err"; then
			fail "embed.sh took $OUT/embed_$bad.c"
		elif grep -q '^[^ ]*: error: ' "$OUT/embed_$bad.err"; then pass; else
			fail "embed.sh refused $OUT/embed_$bad.c without a file: error: line"
		fi
	done
}

job golden golden
driver_object || fail "compiling tests/codegen/driver.c"
job small model tests/codegen/small.pn small Omega d T zoh 0 10 50 100
job rwa model netlists/rwa.pn rwa Omega d F tustin 0 10 50 100
wait
job rwa_isolator model netlists/rwa_isolator.pn rwa_isolator Omega d F zoh 0 10 50 100
job rwa_on_spacecraft model netlists/rwa_on_spacecraft.pn rwa_on_spacecraft Omega d acc zoh 0 10 50 100
wait
job rwa_isolator_on_spacecraft model netlists/rwa_isolator_on_spacecraft.pn rwa_isolator_on_spacecraft Omega d acc zoh 0 10 50 100
job spacecraft model netlists/spacecraft.pn spacecraft - T acc tustin
wait
job refusals refusals
job example example
wait
job template template
job small_fixed model tests/codegen/small.pn small_fixed - d T zoh
wait
job fmu fmu
job single single_precision
wait
job misra misra
wait
cat "$OUT"/tally.* >> "$TALLY" 2>/dev/null
checks=$(grep -c '^ok$\|^FAIL codegen' "$TALLY")
failed=$(grep -c '^FAIL codegen' "$TALLY")
grep -v '^ok$' "$TALLY"
echo "codegen: $checks checks, $failed failed"
[ "$failed" -eq 0 ]
