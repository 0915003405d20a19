# tests/golden/lib_model.sh — sourced by golden cases that compare two models.
# models_equal A.json B.json TOL: the exports (portnet export --format json) have the same
# sizes and, matrix by matrix (A, B, C, D), entries that differ by at most TOL times that
# matrix's largest entry (an absolute floor at the matrix's own scale: entries 1e8 and 1 sit
# side by side in A). Prints the worst entry when they do not; returns 1 then.
models_equal() {
	awk -v tol="$3" '
		function numbers(line, key,   n, i, f) {
			gsub(/[][,]/, " ", line)
			n = split(line, f, " ")
			for (i = 1; i <= n; i++) { k[FNR_FILE, key, ++cnt[FNR_FILE, key]] = f[i] + 0 }
		}
		FNR == 1 { FNR_FILE++ }
		/^  "n[xuy]": / { size[FNR_FILE] = size[FNR_FILE] $0; next }
		/^  "[ABCD]": \[/ { key = substr($0, 4, 1); on = 1; sub(/^  "[ABCD]": \[/, ""); }
		on && /^  "[A-Za-z]/ && !/^  "[ABCD]": / { on = 0 }
		on { numbers($0, key); if ($0 ~ /^  \],?$/) on = 0 }
		END {
			if (size[1] != size[2]) { print "models differ in size: " size[1] " / " size[2]; exit 1 }
			split("A B C D", keys, " ")
			bad = 0
			for (m = 1; m <= 4; m++) {
				key = keys[m]
				if (cnt[1, key] != cnt[2, key]) { print key ": " cnt[1, key] " entries against " cnt[2, key]; exit 1 }
				scale = 0
				for (i = 1; i <= cnt[1, key]; i++) { a = k[1, key, i]; if (a < 0) a = -a; if (a > scale) scale = a }
				worst = 0; at = 0
				for (i = 1; i <= cnt[1, key]; i++) {
					d = k[1, key, i] - k[2, key, i]; if (d < 0) d = -d
					if (d > worst) { worst = d; at = i }
				}
				if (worst > tol * scale) {
					printf "%s entry %d: %.17g against %.17g (difference %.3g, %.3g of the largest entry %.6g)\n", key, at,
					       k[1, key, at], k[2, key, at], worst, worst / scale, scale
					bad = 1
				}
			}
			exit bad
		}' "$1" "$2"
}
