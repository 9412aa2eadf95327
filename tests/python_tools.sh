# Sourced by the tests of tools/ (tools.sh, tools_input.sh) after their usage check: the
# interpreter $py (Debian's /usr/bin/python3, or $MPCVES_PYTHON) and how the tools are started
# ($launch: as themselves, #!/usr/bin/python3, or through $MPCVES_PYTHON); without numpy, h5py or
# matplotlib in it the test skips (exit 77, ctest's SKIP_RETURN_CODE). Sets $here, $input, $tools.
py=${MPCVES_PYTHON-/usr/bin/python3}
launch=()
[ "$py" = /usr/bin/python3 ] || launch=("$py")
if [ -z "$py" ] || ! "$py" -c 'import numpy, h5py, matplotlib' > /dev/null 2>&1; then
    echo "skipped: ${py:-no python} lacks numpy, h5py or matplotlib (on Debian: apt-get install" \
        "python3-numpy python3-h5py python3-matplotlib)"
    exit 77
fi
here=$(cd "$(dirname "${BASH_SOURCE[1]}")" && pwd)
input=$here/../input
tools=$here/../tools
