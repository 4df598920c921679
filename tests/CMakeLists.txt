find_package(GTest REQUIRED)
include(GoogleTest)

# MPI suites run under mpiexec with 1 and 2 ranks. As root, Open MPI needs explicit
# permission; --oversubscribe lets 2 ranks run on a machine that reports fewer slots.
set(JAMVIB_MPIEXEC_FLAGS ${MPIEXEC_PREFLAGS} --oversubscribe)
execute_process(COMMAND id -u OUTPUT_VARIABLE _jamvib_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if(_jamvib_uid STREQUAL "0")
  list(APPEND JAMVIB_MPIEXEC_FLAGS --allow-run-as-root)
endif()

# Under JAMVIB_SANITIZE the plugin is instrumented but the host lmp is not: processes that
# load it need the ASan runtime first in their library list (LD_PRELOAD).
set(JAMVIB_TEST_ENVIRONMENT "")
# A LAMMPS_PLUGIN_PATH of the user's (jamvib-env.sh sets one) would have every LAMMPS of the
# tests load that plugin at start, and LAMMPS ignores a later `plugin load` of the same
# styles: the tests run without it and load the build's plugin themselves.
set(JAMVIB_TEST_ENVIRONMENT_MODIFICATION "LAMMPS_PLUGIN_PATH=unset:")
if(JAMVIB_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE _jamvib_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(JAMVIB_TEST_ENVIRONMENT "LD_PRELOAD=${_jamvib_libasan}")
endif()

# Test support shared by the suites (fixtures, packings, the PETSc environment).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)
add_library(jamvib_mpi_gtest_main STATIC support/mpi_gtest_main.cpp)
target_link_libraries(jamvib_mpi_gtest_main PUBLIC GTest::gtest MPI::MPI_CXX)

# jamvib_mpi_test(NAME target RANKS 1 2 [LABELS ...]): one ctest entry per rank count.
function(jamvib_mpi_test name target)
  cmake_parse_arguments(ARG "" "" "RANKS;LABELS" ${ARGN})
  foreach(ranks IN LISTS ARG_RANKS)
    add_test(NAME ${name}.np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${JAMVIB_MPIEXEC_FLAGS}
                     $<TARGET_FILE:${target}>)
    set_tests_properties(${name}.np${ranks} PROPERTIES PROCESSORS ${ranks} LABELS "mpi;${ARG_LABELS}")
  endforeach()
endfunction()

add_executable(test_core core/cycle/test_cosine_profile.cpp core/structure/test_contact_order.cpp core/nonaffine/test_nonaffine.cpp core/dump/test_dump_frame.cpp core/dump/test_dump_fast_parse.cpp core/structure/test_structure_factor.cpp core/mechanics/test_hessian.cpp
                         core/contacts/test_contact_law.cpp)
target_link_libraries(test_core PRIVATE jamvib::core GTest::gtest_main)
gtest_discover_tests(test_core PROPERTIES LABELS core)

if(JAMVIB_BUILD_ANALYZER)
  add_executable(test_analyzer_serial analyzer/parallel/test_stack.cpp analyzer/cli/test_command_line.cpp analyzer/cycle/test_jamming.cpp
                                      analyzer/cycle/test_alpha_law.cpp analyzer/cycle/test_states.cpp
                                      analyzer/io/test_tables.cpp)
  target_link_libraries(test_analyzer_serial PRIVATE jamvib::analyzer GTest::gtest_main)
  gtest_discover_tests(test_analyzer_serial PROPERTIES LABELS analyzer)

  if(JAMVIB_BUILD_PLUGIN AND LAMMPS_BINARY)
    add_executable(test_analyzer_frames analyzer/structure/test_frames_structure.cpp)
    target_link_libraries(test_analyzer_frames PRIVATE jamvib::analyzer GTest::gtest_main)
    target_compile_definitions(test_analyzer_frames PRIVATE
      JAMVIB_PLUGIN_FILE="$<TARGET_FILE:jamvibplugin>" JAMVIB_LAMMPS_BINARY="${LAMMPS_BINARY}")
    add_dependencies(test_analyzer_frames jamvibplugin)
    gtest_discover_tests(test_analyzer_frames PROPERTIES LABELS analyzer ENVIRONMENT "${JAMVIB_TEST_ENVIRONMENT}"
                         ENVIRONMENT_MODIFICATION "${JAMVIB_TEST_ENVIRONMENT_MODIFICATION}")

    add_test(NAME analyzer.hostile_inputs
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/cli/test_hostile_inputs.sh $<TARGET_FILE:jamvib>
                     ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(analyzer.hostile_inputs PROPERTIES PROCESSORS 2 LABELS "analyzer;mpi")

    add_test(NAME analyzer.frames_over_ranks
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/io/test_frames_over_ranks.sh ${LAMMPS_BINARY}
                     $<TARGET_FILE:jamvib> ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(analyzer.frames_over_ranks PROPERTIES PROCESSORS 2 LABELS "analyzer;mpi")

    # LAMMPS binary dumps read directly: the same tables as from the text dumps of the same
    # frames; truncated and corrupted binary files are clear errors.
    add_test(NAME analyzer.binary_dumps
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/io/test_binary_dumps.sh ${LAMMPS_BINARY}
                     $<TARGET_FILE:jamvib> ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(analyzer.binary_dumps PROPERTIES PROCESSORS 2 LABELS "analyzer;mpi")

    # Per-atom results as LAMMPS dumps (structure, chi, modes --dump): read back by LAMMPS
    # (rerun) and by jamvib bit for bit, the same on 1 and 2 ranks, refused paths.
    add_test(NAME analyzer.per_atom_dump
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/io/test_per_atom_dump.sh ${LAMMPS_BINARY}
                     $<TARGET_FILE:jamvib> ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(analyzer.per_atom_dump PROPERTIES PROCESSORS 2 LABELS "analyzer;mpi")
    # The portable style (--dump-style portable) read by ASE, MDAnalysis, LAMMPS and jamvib
    # against the ovito style's numbers; skipped without ASE or MDAnalysis (Debian's
    # python3-ase and python3-mdanalysis, which install-deps.sh gives /usr/bin/python3).
    add_test(NAME analyzer.dump_readers
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/io/test_dump_readers.py
                     --lammps ${LAMMPS_BINARY} --jamvib $<TARGET_FILE:jamvib>
                     --docs ${PROJECT_SOURCE_DIR}/docs/outputs.md)
    set_tests_properties(analyzer.dump_readers PROPERTIES SKIP_RETURN_CODE 77 LABELS analyzer)

    # Dynamical matrix, pressure tensor, stress/atom and Z against LAMMPS's own for every
    # contact law, with fix wall/gran walls (LAMMPS through its library API).
    if(LAMMPS_LIBRARY)
      add_executable(test_contact_laws_vs_lammps analyzer/structure/test_contact_laws_vs_lammps.cpp)
      target_link_libraries(test_contact_laws_vs_lammps PRIVATE jamvib::analyzer jamvib_lammps jamvib_mpi_gtest_main)
      jamvib_mpi_test(analyzer.contact_laws_vs_lammps test_contact_laws_vs_lammps RANKS 1 2 LABELS analyzer)
    endif()
  endif()

  add_executable(test_analyzer_mpi analyzer/vibrations/test_slepc_chain.cpp)
  target_link_libraries(test_analyzer_mpi PRIVATE jamvib::analyzer jamvib_mpi_gtest_main)
  jamvib_mpi_test(analyzer.slepc_chain test_analyzer_mpi RANKS 1 2 LABELS analyzer)

  add_executable(test_vibrations analyzer/vibrations/test_vibrations.cpp)
  target_link_libraries(test_vibrations PRIVATE jamvib::analyzer jamvib_mpi_gtest_main)
  jamvib_mpi_test(analyzer.vibrations test_vibrations RANKS 1 2 LABELS analyzer)

  # Inertia counts when MUMPS runs out of working space (delayed pivots forced by a shift at
  # the diagonal): the retry with a larger margin, the cap, the user's ICNTL(14)/ICNTL(23).
  add_executable(test_mumps_workspace analyzer/vibrations/test_mumps_workspace.cpp)
  target_link_libraries(test_mumps_workspace PRIVATE jamvib::analyzer jamvib_mpi_gtest_main)
  jamvib_mpi_test(analyzer.mumps_workspace test_mumps_workspace RANKS 1 2 LABELS analyzer)

  # Disordered packings at force balance from the host LAMMPS (FIRE), made once per test run.
  if(LAMMPS_BINARY)
    set(_packings ${CMAKE_CURRENT_BINARY_DIR}/packings)
    add_test(NAME analyzer.make_packings
             COMMAND bash -c "set -e; mkdir -p '${_packings}'; cd '${_packings}'
               '${LAMMPS_BINARY}' -in '${CMAKE_CURRENT_SOURCE_DIR}/analyzer/jammed_packing.lmp' -log none -screen none -var out jammed.dump
               '${LAMMPS_BINARY}' -in '${CMAKE_CURRENT_SOURCE_DIR}/analyzer/jammed_packing.lmp' -log none -screen none -var out floppy.dump -var phi 0.80 -var steps 300")
    set_tests_properties(analyzer.make_packings PROPERTIES FIXTURES_SETUP packings LABELS analyzer)
    # The README's "Analyse your own dump" session, verbatim, from an install.
    add_test(NAME e2e.readme_session
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_readme_session.sh ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR} ${CMAKE_COMMAND} ${_packings})
    set_tests_properties(e2e.readme_session PROPERTIES FIXTURES_REQUIRED packings LABELS e2e RESOURCE_LOCK install_manifest)
    add_executable(test_vibrations_jammed analyzer/vibrations/test_vibrations_jammed.cpp)
    target_link_libraries(test_vibrations_jammed PRIVATE jamvib::analyzer jamvib_mpi_gtest_main)
    target_compile_definitions(test_vibrations_jammed PRIVATE
      JAMVIB_JAMMED_DUMP="${_packings}/jammed.dump" JAMVIB_FLOPPY_DUMP="${_packings}/floppy.dump")
    jamvib_mpi_test(analyzer.vibrations_jammed test_vibrations_jammed RANKS 1 2 LABELS analyzer)
    foreach(ranks 1 2)
      set_tests_properties(analyzer.vibrations_jammed.np${ranks} PROPERTIES FIXTURES_REQUIRED packings)
    endforeach()
    # Elastic constants: closed forms (crystals), invariances on the jammed packing.
    add_executable(test_moduli analyzer/mechanics/test_moduli.cpp)
    target_link_libraries(test_moduli PRIVATE jamvib::analyzer jamvib_mpi_gtest_main)
    target_compile_definitions(test_moduli PRIVATE JAMVIB_JAMMED_DUMP="${_packings}/jammed.dump")
    jamvib_mpi_test(analyzer.moduli test_moduli RANKS 1 2 LABELS analyzer)
    foreach(ranks 1 2)
      set_tests_properties(analyzer.moduli.np${ranks} PROPERTIES FIXTURES_REQUIRED packings)
    endforeach()
    # Against LAMMPS straining the same packing (finite_strain.py: change_box remap, FIRE,
    # central differences of compute pressure), 2d and 3d, hooke and hertz, 1 and 2 ranks.
    # (finite_strain.py needs numpy: the package's Python, else Debian's, which
    # install-deps.sh gives python3-numpy.)
    set(_jamvib_numpy_python /usr/bin/python3)
    if(Python3_EXECUTABLE)
      set(_jamvib_numpy_python ${Python3_EXECUTABLE})
    endif()
    foreach(_case 2:hooke 2:hertz 3:hooke 3:hertz)
      string(REPLACE ":" ";" _parts "${_case}")
      list(GET _parts 0 _dim)
      list(GET _parts 1 _law)
      add_test(NAME analyzer.moduli_vs_lammps.${_dim}d_${_law}
               COMMAND ${_jamvib_numpy_python} ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/mechanics/test_moduli_vs_lammps.py
                       --lammps ${LAMMPS_BINARY} --jamvib $<TARGET_FILE:jamvib> --dim ${_dim} --law ${_law}
                       --mpiexec ${MPIEXEC_EXECUTABLE} -- ${JAMVIB_MPIEXEC_FLAGS})
      set_tests_properties(analyzer.moduli_vs_lammps.${_dim}d_${_law} PROPERTIES PROCESSORS 2 LABELS "analyzer;mpi")
    endforeach()
    add_test(NAME analyzer.modes_cli
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/vibrations/test_modes_cli.sh $<TARGET_FILE:jamvib>
                     ${_packings}/jammed.dump ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(analyzer.modes_cli PROPERTIES FIXTURES_REQUIRED packings PROCESSORS 2 LABELS "analyzer;mpi")
    add_test(NAME analyzer.resume
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/io/test_resume.sh $<TARGET_FILE:jamvib>
                     ${_packings}/jammed.dump ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(analyzer.resume PROPERTIES FIXTURES_REQUIRED packings PROCESSORS 2 LABELS "analyzer;mpi")
    add_test(NAME analyzer.stability_cli
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/cli/test_stability_cli.sh $<TARGET_FILE:jamvib>
                     ${_packings}/jammed.dump)
    set_tests_properties(analyzer.stability_cli PROPERTIES FIXTURES_REQUIRED packings LABELS analyzer)
    # Hostile option values over the CLI, a seeded bounded campaign: a clear refusal that
    # leaves nothing, or complete outputs without an infinite number; never a signal or a hang.
    add_test(NAME analyzer.option_fuzz
             COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/cli/test_option_fuzz.py $<TARGET_FILE:jamvib>
                     ${_packings}/jammed.dump 160 20261219)
    set_tests_properties(analyzer.option_fuzz PROPERTIES FIXTURES_REQUIRED packings LABELS analyzer)
    add_test(NAME analyzer.dynmat_vs_lammps
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/vibrations/test_dynmat_vs_lammps.sh ${LAMMPS_BINARY} $<TARGET_FILE:jamvib>
                     ${_packings}/jammed.dump ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/vibrations/dynmat_lammps.lmp)
    set_tests_properties(analyzer.dynmat_vs_lammps PROPERTIES FIXTURES_REQUIRED packings LABELS analyzer)
    # Every table loads in numpy (no empty field: undefined is nan), its JSON gives the unit of
    # every column, and progress goes to a file only with --progress, without \r.
    add_test(NAME analyzer.tables_load
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyzer/io/test_tables_load.sh $<TARGET_FILE:jamvib>
                     ${_packings}/jammed.dump ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(analyzer.tables_load PROPERTIES FIXTURES_REQUIRED packings PROCESSORS 2 LABELS "analyzer;mpi")
    # The Python package (python/) against the CLI on the same packing, and the docs' example;
    # Frame.from_lammps through the host LAMMPS's Python module (beside its liblammps.so).
    if(JAMVIB_PYTHON)
      string(REPLACE ";" " " _jamvib_mpiexec_flags "${JAMVIB_MPIEXEC_FLAGS}")
      set(_jamvib_lammps_python "")
      if(LAMMPS_LIBRARY)
        get_filename_component(_jamvib_lammps_lib "${LAMMPS_LIBRARY}" DIRECTORY)
        get_filename_component(_jamvib_lammps_python_dir "${_jamvib_lammps_lib}/../lammps/python" ABSOLUTE)
        if(EXISTS "${_jamvib_lammps_python_dir}/lammps")
          set(_jamvib_lammps_python "JAMVIB_LAMMPS_PYTHON=${_jamvib_lammps_python_dir};LD_LIBRARY_PATH=${_jamvib_lammps_lib}")
        endif()
      endif()
      add_test(NAME python.package
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
      set_tests_properties(python.package PROPERTIES FIXTURES_REQUIRED packings LABELS python RESOURCE_LOCK install_manifest
        PROCESSORS 2
        ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;JAMVIB_CLI=$<TARGET_FILE:jamvib>;JAMVIB_JAMMED_DUMP=${_packings}/jammed.dump;JAMVIB_LAMMPS=${LAMMPS_BINARY};JAMVIB_SOURCE_DIR=${PROJECT_SOURCE_DIR};JAMVIB_BUILD_DIR=${PROJECT_BINARY_DIR};JAMVIB_CMAKE=${CMAKE_COMMAND};JAMVIB_MPIEXEC=${MPIEXEC_EXECUTABLE};JAMVIB_MPIEXEC_FLAGS=${_jamvib_mpiexec_flags};${_jamvib_lammps_python}")
    endif()
  endif()
endif()

if(JAMVIB_BUILD_PLUGIN)
  if(NOT LAMMPS_LIBRARY OR NOT LAMMPS_BINARY)
    message(WARNING "jamvib: plugin tests need LAMMPS_LIBRARY and LAMMPS_BINARY; they are skipped")
  else()
    add_executable(test_plugin_mpi plugin/test_plugin_load.cpp plugin/test_fix_deform_cosine.cpp
                                   plugin/test_compute_contactorder_atom.cpp plugin/test_compute_nonaffine_atom.cpp
                                   plugin/test_stability.cpp plugin/test_workflows.cpp
                                   plugin/lammps_fixture.cpp)
    target_link_libraries(test_plugin_mpi PRIVATE jamvib::core jamvib_lammps jamvib_mpi_gtest_main)
    target_include_directories(test_plugin_mpi PRIVATE ${PROJECT_SOURCE_DIR}/lammps-plugin)    # lammps_compat.h
    target_compile_definitions(test_plugin_mpi PRIVATE
      JAMVIB_PLUGIN_FILE="$<TARGET_FILE:jamvibplugin>"
      JAMVIB_LAMMPS_BINARY="${LAMMPS_BINARY}")
    add_dependencies(test_plugin_mpi jamvibplugin)
    jamvib_mpi_test(plugin test_plugin_mpi RANKS 1 2 LABELS plugin)

    # LAMMPS's own examples/pour/in.pour.2d with the plugin's styles added (1 and 2 ranks).
    add_test(NAME plugin.lammps_example_pour2d
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin/test_lammps_example.sh ${LAMMPS_BINARY}
                     $<TARGET_FILE:jamvibplugin> ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
    set_tests_properties(plugin.lammps_example_pour2d PROPERTIES PROCESSORS 2 LABELS "plugin;mpi")

    add_executable(test_plugin_host plugin/test_plugin_host.cpp)
    target_link_libraries(test_plugin_host PRIVATE GTest::gtest_main)
    target_compile_definitions(test_plugin_host PRIVATE
      JAMVIB_PLUGIN_FILE="$<TARGET_FILE:jamvibplugin>" JAMVIB_LAMMPS_BINARY="${LAMMPS_BINARY}"
      JAMVIB_LAMMPS_LIBRARY="${LAMMPS_LIBRARY}")
    add_dependencies(test_plugin_host jamvibplugin)
    gtest_discover_tests(test_plugin_host PROPERTIES LABELS plugin ENVIRONMENT "${JAMVIB_TEST_ENVIRONMENT}"
                         ENVIRONMENT_MODIFICATION "${JAMVIB_TEST_ENVIRONMENT_MODIFICATION}")
  endif()
endif()

# The main job end to end on a tiny scene (needs the plugin, the analyzer and the host LAMMPS).
if(JAMVIB_BUILD_PLUGIN AND JAMVIB_BUILD_ANALYZER AND LAMMPS_BINARY)
  add_test(NAME e2e.main_job COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_main_job.sh ${PROJECT_SOURCE_DIR}
                                     ${PROJECT_BINARY_DIR} ${CMAKE_COMMAND})
  set_tests_properties(e2e.main_job PROPERTIES LABELS e2e PROCESSORS 2 RESOURCE_LOCK install_manifest)
  # The same in 3d (--dim 3): spheres, checked against O'Hern et al. 2003 and Silbert et al. 2005.
  add_test(NAME e2e.main_job_3d COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_main_job_3d.sh ${PROJECT_SOURCE_DIR}
                                        ${PROJECT_BINARY_DIR})
  set_tests_properties(e2e.main_job_3d PROPERTIES LABELS e2e PROCESSORS 2)
  # The multi-node recipe (inputs/cluster.sbatch) under a stand-in 2-task allocation.
  add_test(NAME e2e.cluster_recipe COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_cluster_recipe.sh
                                           ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(e2e.cluster_recipe PROPERTIES LABELS "e2e;mpi" PROCESSORS 2)
  # LAMMPS's examples/pour/in.pour.2d analysed as docs/analyzer.md's "Analyse your own granular run".
  add_test(NAME e2e.pour_analysis
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_pour_analysis.sh ${LAMMPS_BINARY} $<TARGET_FILE:jamvib>
                   ${MPIEXEC_EXECUTABLE} ${JAMVIB_MPIEXEC_FLAGS})
  set_tests_properties(e2e.pour_analysis PROPERTIES LABELS "e2e;mpi" PROCESSORS 2)
  # LAMMPS's examples/granular/in.pour.drum (frictional, 3d) analysed frictionless: alpha is
  # not reported on its unstable matrix, and the all-rattler case names the rattler rule.
  add_test(NAME e2e.drum_unstable
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_drum_unstable.sh ${LAMMPS_BINARY} $<TARGET_FILE:jamvib>)
  set_tests_properties(e2e.drum_unstable PROPERTIES LABELS e2e)
endif()

add_test(NAME toolchain.build_lammps_errors
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/toolchain/test_build_lammps_errors.sh
                 ${PROJECT_SOURCE_DIR}/cmake/build-lammps.sh)
set_tests_properties(toolchain.build_lammps_errors PROPERTIES LABELS toolchain)
# The concept folders include only themselves and the folders before them in the data flow.
add_test(NAME toolchain.doc_links
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/toolchain/check_doc_links.py ${PROJECT_SOURCE_DIR})
set_tests_properties(toolchain.doc_links PROPERTIES LABELS toolchain)
add_test(NAME toolchain.include_layering
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/toolchain/check_layering.py ${PROJECT_SOURCE_DIR})
set_tests_properties(toolchain.include_layering PROPERTIES LABELS toolchain)

# Benchmarks: built with the project, run by tests/benchmarks/run.sh, never by ctest.
add_executable(bench_structure_factor benchmarks/bench_structure_factor.cpp)
target_link_libraries(bench_structure_factor PRIVATE jamvib::core)

# Every test added here (not the discovered GoogleTest cases, set above) gets the
# sanitizer environment.
get_property(_jamvib_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${_jamvib_tests} PROPERTIES ENVIRONMENT_MODIFICATION "${JAMVIB_TEST_ENVIRONMENT_MODIFICATION}")
if(JAMVIB_TEST_ENVIRONMENT)
  set_tests_properties(${_jamvib_tests} PROPERTIES ENVIRONMENT "${JAMVIB_TEST_ENVIRONMENT}")
endif()
