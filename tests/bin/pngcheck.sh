# png_ok FILE WIDTH HEIGHT: FILE is a PNG (signature, IHDR) of that size, over 2 kB.
# Sourced by the e2e tests (POSIX sh, od).
png_ok() {
	[ -f "$1" ] || { echo "# $1: missing"; return 1; }
	sig=$(od -An -tx1 -N8 "$1" | tr -d ' \n')
	[ "$sig" = "89504e470d0a1a0a" ] || { echo "# $1: not a PNG ($sig)"; return 1; }
	dims=$(od -An -tu1 -j16 -N8 "$1" | awk '{ printf "%dx%d", (($1*256+$2)*256+$3)*256+$4, (($5*256+$6)*256+$7)*256+$8 }')
	[ "$dims" = "$2x$3" ] || { echo "# $1: $dims, want $2x$3"; return 1; }
	size=$(wc -c < "$1")
	[ "$size" -gt 2048 ] || { echo "# $1: only $size bytes"; return 1; }
}
