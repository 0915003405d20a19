# tests/golden/runtime_alloc.sh — every allocation of libportnet goes through its one allocator,
# pni_storage_alloc / pni_storage_free (runtime/storage.c), so that test_faults, which fails
# each request of the allocator in turn, reaches every allocation site. Fails, naming the
# places, on any other call of the C allocator in runtime/: in the sources (a call written
# there) and in the objects (one that came in through a macro or an inline function).
BUILD=${BUILD:-build}
status=0
calls='(^|[^A-Za-z0-9_])(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|strdup|strndup)[[:space:]]*\('
found=$(grep -nE "$calls" runtime/*.c runtime/*.h | grep -v '^runtime/storage\.c:')
if [ -n "$found" ]; then
	echo "runtime_alloc: the C allocator called outside runtime/storage.c:"
	printf '%s\n' "$found"
	status=1
fi
for o in "$BUILD"/obj/runtime/*.o; do
	[ -f "$o" ] || { echo "runtime_alloc: no objects in $BUILD/obj/runtime"; exit 1; }
	case $o in */storage.o) continue;; esac
	used=$(nm -u "$o" | awk '{print $NF}' | grep -xE 'malloc|calloc|realloc|free|aligned_alloc|posix_memalign|strdup|strndup')
	if [ -n "$used" ]; then
		echo "runtime_alloc: $o uses" $used "(not through pni_storage_alloc)"
		status=1
	fi
done
exit $status
