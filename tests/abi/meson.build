# ABI and packaging tests (docs/abi.md).  Header, map and symbol lists are
# read when the tests run, so new public headers and map entries are covered
# without reconfiguring.
python3 = find_program('python3')
abi_headers = src_root / 'include' / 'dieselsim'
abi_map = src_root / 'lib' / 'dieselsim.map'

# The ABI gate against the committed release baseline.
test('abi_gate', find_program('check-abi.sh'),
     args: [files('dieselsim-0.1.abi'), libdieselsim.full_path(), abi_headers,
            files('dieselsim.suppr')],
     env: {'DS_ABI_DEBUG': get_option('debug') ? 'true' : 'false'},
     depends: libdieselsim, suite: 'abi')
test('abi_gate_selftest', find_program('selftest-abi.sh'),
     args: [' '.join(cc.cmd_array()), files('check-abi.sh'), files('dieselsim.suppr')],
     suite: 'abi')

# Exported symbols = the version script = the DS_API functions.
test('exported_symbols', python3,
     args: [files('check-symbols.py'), libdieselsim.full_path(), abi_map, abi_headers,
            find_program('nm', required: false).found() ? 'nm' : 'nm-not-found'],
     depends: libdieselsim, suite: 'abi')

# Layout history of the public structs, and the version query.
abi_layout = executable('test_abi_layout', 'test_abi_layout.c',
                        include_directories: include_directories('..'),
                        dependencies: [dieselsim_dep, check_dep])
test('abi_layout', abi_layout, env: test_env, protocol: 'tap', suite: 'abi')

# Every public header alone, as -std=c99 -pedantic -Werror and as C++.
test('headers_c99', python3,
     args: [files('check-headers.py'), 'c', src_root / 'include', cc.cmd_array()],
     suite: 'abi')
cxx_found = add_languages('cpp', required: false, native: false)
cxx_cmd = cxx_found ? meson.get_compiler('cpp').cmd_array() : ['c++-not-found']
test('headers_cxx', python3,
     args: [files('check-headers.py'), 'c++', src_root / 'include', cxx_cmd], suite: 'abi')
if cxx_found
  cxx_link = executable('test_cxx_link', 'cxx_link.cpp', dependencies: dieselsim_dep,
                        override_options: ['cpp_std=c++11'])
  test('cxx_link', cxx_link, protocol: 'tap', suite: 'abi')
endif

# Every public function and parameter documented (doxygen: types, fields, values).
test('api_docs', python3, args: [files('check-api-docs.py'), abi_headers], suite: 'abi')
test('doxygen', find_program('check-doxygen.sh'), args: [doxyfile], suite: 'abi')
# The HTML reference itself builds cleanly, without Graphviz too, README as main page.
test('doxygen_build', find_program('check-doxygen-build.sh'), args: [doxyfile], suite: 'abi',
     timeout: 120)
