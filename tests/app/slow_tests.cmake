# Read by ctest after the discovered app tests (TEST_INCLUDE_FILES, tests/app/CMakeLists.txt).
# In a fresh build directory ctest has no timings of its own yet and starts tests in the order
# they are defined, so a suite could end on one of these alone. COST is their rough duration in
# seconds under the sanitizers; ctest starts the costliest first. A name that no longer exists
# is ignored (and the suite only loses this ordering).
set(sslrl_slow_app_tests
  MainTrain.TrainsEvaluatesAndWritesEveryOutputFile 30
  MainInput.NumbersAreParsedStrictlyOnEveryCommand 27
  NetCommands.SuccessRateOverUdpMatchesInProcessWithinTheInterval 21
  Report.ResultsAreTheSameWhateverTheNumberOfJobs 15
  ShippedExperiments.ShortTrainingOnAKeeperExperimentBeatsARandomPolicy 15
  TrainResume.KilledAtAnyPointAndResumedIsBitIdenticalToAnUninterruptedRun 13
  NetCommands.LearnedModelPlaysThroughTheUdpPath 10
  TrainResume.ReportStopsOnCtrlCAndTheSameCommandContinues 8
  Report.TinyBudgetWritesEveryPromisedFileAndReusesItsModels 7
  TrainResume.CtrlCFinishesTheRoundSavesAndSaysHowToResume 7
  TrainResume.HostileCheckpointFieldsAreRefusedWithOneLineAndExitTwo 6
  Report.ACpuTimeThatAReusedRunDidNotRecordIsUnknownNotZero 5
  NetCommands.PlayObeysARefereeSequenceOfHaltStopAndNormalStart 5)
list(LENGTH sslrl_slow_app_tests sslrl_n)
math(EXPR sslrl_last "${sslrl_n} - 1")
foreach(sslrl_i RANGE 0 ${sslrl_last} 2)
  math(EXPR sslrl_j "${sslrl_i} + 1")
  list(GET sslrl_slow_app_tests ${sslrl_i} sslrl_name)
  list(GET sslrl_slow_app_tests ${sslrl_j} sslrl_cost)
  set_tests_properties("${sslrl_name}" PROPERTIES COST ${sslrl_cost})
endforeach()
