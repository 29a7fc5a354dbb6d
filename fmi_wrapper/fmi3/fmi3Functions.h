/* FMI 3.0 (Functional Mock-up Interface 3.0.x) types and functions, written for thermodem
   from the types and signatures the standard publishes (section 2.2). One header: platform
   types, callback types, and every function as a prototype and a function type
   (<name>TYPE) for importers that load an FMU with dlsym.

   Define FMI3_FUNCTION_EXPORT before including it to give the prototypes an attribute
   (the FMU exports them with default visibility). */
#ifndef THERMODEM_FMI3_FUNCTIONS_H
#define THERMODEM_FMI3_FUNCTIONS_H

#include <stddef.h>
#include <stdint.h>
#ifndef __cplusplus
#include <stdbool.h>
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define fmi3Version "3.0"

typedef void* fmi3Instance;
typedef void* fmi3InstanceEnvironment;
typedef void* fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char* fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte* fmi3Binary;
typedef bool fmi3Clock;

#define fmi3True true
#define fmi3False false
#define fmi3ClockActive true
#define fmi3ClockInactive false

typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef enum { fmi3ModelExchange, fmi3CoSimulation, fmi3ScheduledExecution } fmi3Type;
typedef enum { fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete, fmi3Dependent } fmi3DependencyKind;
typedef enum { fmi3IntervalNotYetKnown, fmi3IntervalUnchanged, fmi3IntervalChanged } fmi3IntervalQualifier;

typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment instanceEnvironment, fmi3Status status,
                                       fmi3String category, fmi3String message);
typedef void (*fmi3ClockUpdateCallback)(fmi3InstanceEnvironment instanceEnvironment);
typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3Float64 intermediateUpdateTime,
                                               fmi3Boolean intermediateVariableSetRequested,
                                               fmi3Boolean intermediateVariableGetAllowed,
                                               fmi3Boolean intermediateStepFinished, fmi3Boolean canReturnEarly,
                                               fmi3Boolean* earlyReturnRequested, fmi3Float64* earlyReturnTime);
typedef void (*fmi3LockPreemptionCallback)(void);
typedef void (*fmi3UnlockPreemptionCallback)(void);

#define FMI3_VR_ARGS fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences
#define FMI3_GETTER(T) (FMI3_VR_ARGS, T values[], size_t nValues)
#define FMI3_SETTER(T) (FMI3_VR_ARGS, const T values[], size_t nValues)

/* X(return type, name, parameter list) for every function of FMI 3.0. */
#define FMI3_FUNCTION_LIST(X)                                                                                 \
  X(const char*, fmi3GetVersion, (void))                                                                      \
  X(fmi3Status, fmi3SetDebugLogging,                                                                          \
    (fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories, const fmi3String categories[]))         \
  X(fmi3Instance, fmi3InstantiateModelExchange,                                                               \
    (fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,    \
     fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage))  \
  X(fmi3Instance, fmi3InstantiateCoSimulation,                                                                \
    (fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,    \
     fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,                        \
     const fmi3ValueReference requiredIntermediateVariables[], size_t nRequiredIntermediateVariables,         \
     fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,                          \
     fmi3IntermediateUpdateCallback intermediateUpdate))                                                      \
  X(fmi3Instance, fmi3InstantiateScheduledExecution,                                                          \
    (fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath, fmi3Boolean visible,    \
     fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment, fmi3LogMessageCallback logMessage,   \
     fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lockPreemption,                          \
     fmi3UnlockPreemptionCallback unlockPreemption))                                                          \
  X(void, fmi3FreeInstance, (fmi3Instance instance))                                                          \
  X(fmi3Status, fmi3EnterInitializationMode,                                                                  \
    (fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance, fmi3Float64 startTime,       \
     fmi3Boolean stopTimeDefined, fmi3Float64 stopTime))                                                      \
  X(fmi3Status, fmi3ExitInitializationMode, (fmi3Instance instance))                                          \
  X(fmi3Status, fmi3EnterEventMode, (fmi3Instance instance))                                                  \
  X(fmi3Status, fmi3Terminate, (fmi3Instance instance))                                                       \
  X(fmi3Status, fmi3Reset, (fmi3Instance instance))                                                           \
  X(fmi3Status, fmi3GetFloat32, FMI3_GETTER(fmi3Float32))                                                     \
  X(fmi3Status, fmi3GetFloat64, FMI3_GETTER(fmi3Float64))                                                     \
  X(fmi3Status, fmi3GetInt8, FMI3_GETTER(fmi3Int8))                                                           \
  X(fmi3Status, fmi3GetUInt8, FMI3_GETTER(fmi3UInt8))                                                         \
  X(fmi3Status, fmi3GetInt16, FMI3_GETTER(fmi3Int16))                                                         \
  X(fmi3Status, fmi3GetUInt16, FMI3_GETTER(fmi3UInt16))                                                       \
  X(fmi3Status, fmi3GetInt32, FMI3_GETTER(fmi3Int32))                                                         \
  X(fmi3Status, fmi3GetUInt32, FMI3_GETTER(fmi3UInt32))                                                       \
  X(fmi3Status, fmi3GetInt64, FMI3_GETTER(fmi3Int64))                                                         \
  X(fmi3Status, fmi3GetUInt64, FMI3_GETTER(fmi3UInt64))                                                       \
  X(fmi3Status, fmi3GetBoolean, FMI3_GETTER(fmi3Boolean))                                                     \
  X(fmi3Status, fmi3GetString, FMI3_GETTER(fmi3String))                                                       \
  X(fmi3Status, fmi3GetBinary, (FMI3_VR_ARGS, size_t valueSizes[], fmi3Binary values[], size_t nValues))      \
  X(fmi3Status, fmi3GetClock, (FMI3_VR_ARGS, fmi3Clock values[]))                                             \
  X(fmi3Status, fmi3SetFloat32, FMI3_SETTER(fmi3Float32))                                                     \
  X(fmi3Status, fmi3SetFloat64, FMI3_SETTER(fmi3Float64))                                                     \
  X(fmi3Status, fmi3SetInt8, FMI3_SETTER(fmi3Int8))                                                           \
  X(fmi3Status, fmi3SetUInt8, FMI3_SETTER(fmi3UInt8))                                                         \
  X(fmi3Status, fmi3SetInt16, FMI3_SETTER(fmi3Int16))                                                         \
  X(fmi3Status, fmi3SetUInt16, FMI3_SETTER(fmi3UInt16))                                                       \
  X(fmi3Status, fmi3SetInt32, FMI3_SETTER(fmi3Int32))                                                         \
  X(fmi3Status, fmi3SetUInt32, FMI3_SETTER(fmi3UInt32))                                                       \
  X(fmi3Status, fmi3SetInt64, FMI3_SETTER(fmi3Int64))                                                         \
  X(fmi3Status, fmi3SetUInt64, FMI3_SETTER(fmi3UInt64))                                                       \
  X(fmi3Status, fmi3SetBoolean, FMI3_SETTER(fmi3Boolean))                                                     \
  X(fmi3Status, fmi3SetString, FMI3_SETTER(fmi3String))                                                       \
  X(fmi3Status, fmi3SetBinary,                                                                                \
    (FMI3_VR_ARGS, const size_t valueSizes[], const fmi3Binary values[], size_t nValues))                     \
  X(fmi3Status, fmi3SetClock, (FMI3_VR_ARGS, const fmi3Clock values[]))                                       \
  X(fmi3Status, fmi3GetNumberOfVariableDependencies,                                                          \
    (fmi3Instance instance, fmi3ValueReference valueReference, size_t* nDependencies))                        \
  X(fmi3Status, fmi3GetVariableDependencies,                                                                  \
    (fmi3Instance instance, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],                 \
     fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],                                \
     fmi3DependencyKind dependencyKinds[], size_t nDependencies))                                             \
  X(fmi3Status, fmi3GetFMUState, (fmi3Instance instance, fmi3FMUState* FMUState))                             \
  X(fmi3Status, fmi3SetFMUState, (fmi3Instance instance, fmi3FMUState FMUState))                              \
  X(fmi3Status, fmi3FreeFMUState, (fmi3Instance instance, fmi3FMUState* FMUState))                            \
  X(fmi3Status, fmi3SerializedFMUStateSize, (fmi3Instance instance, fmi3FMUState FMUState, size_t* size))     \
  X(fmi3Status, fmi3SerializeFMUState,                                                                        \
    (fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size))                  \
  X(fmi3Status, fmi3DeserializeFMUState,                                                                      \
    (fmi3Instance instance, const fmi3Byte serializedState[], size_t size, fmi3FMUState* FMUState))           \
  X(fmi3Status, fmi3GetDirectionalDerivative,                                                                 \
    (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,                            \
     const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,               \
     fmi3Float64 sensitivity[], size_t nSensitivity))                                                         \
  X(fmi3Status, fmi3GetAdjointDerivative,                                                                     \
    (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,                            \
     const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,               \
     fmi3Float64 sensitivity[], size_t nSensitivity))                                                         \
  X(fmi3Status, fmi3EnterConfigurationMode, (fmi3Instance instance))                                          \
  X(fmi3Status, fmi3ExitConfigurationMode, (fmi3Instance instance))                                           \
  X(fmi3Status, fmi3GetIntervalDecimal,                                                                       \
    (FMI3_VR_ARGS, fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]))                              \
  X(fmi3Status, fmi3GetIntervalFraction,                                                                      \
    (FMI3_VR_ARGS, fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]))      \
  X(fmi3Status, fmi3GetShiftDecimal, (FMI3_VR_ARGS, fmi3Float64 shifts[]))                                    \
  X(fmi3Status, fmi3GetShiftFraction, (FMI3_VR_ARGS, fmi3UInt64 counters[], fmi3UInt64 resolutions[]))        \
  X(fmi3Status, fmi3SetIntervalDecimal, (FMI3_VR_ARGS, const fmi3Float64 intervals[]))                        \
  X(fmi3Status, fmi3SetIntervalFraction,                                                                      \
    (FMI3_VR_ARGS, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]))                              \
  X(fmi3Status, fmi3SetShiftDecimal, (FMI3_VR_ARGS, const fmi3Float64 shifts[]))                              \
  X(fmi3Status, fmi3SetShiftFraction, (FMI3_VR_ARGS, const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])) \
  X(fmi3Status, fmi3EvaluateDiscreteStates, (fmi3Instance instance))                                          \
  X(fmi3Status, fmi3UpdateDiscreteStates,                                                                     \
    (fmi3Instance instance, fmi3Boolean* discreteStatesNeedUpdate, fmi3Boolean* terminateSimulation,          \
     fmi3Boolean* nominalsOfContinuousStatesChanged, fmi3Boolean* valuesOfContinuousStatesChanged,            \
     fmi3Boolean* nextEventTimeDefined, fmi3Float64* nextEventTime))                                          \
  /* Model Exchange */                                                                                        \
  X(fmi3Status, fmi3EnterContinuousTimeMode, (fmi3Instance instance))                                         \
  X(fmi3Status, fmi3CompletedIntegratorStep,                                                                  \
    (fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean* enterEventMode,        \
     fmi3Boolean* terminateSimulation))                                                                       \
  X(fmi3Status, fmi3SetTime, (fmi3Instance instance, fmi3Float64 time))                                       \
  X(fmi3Status, fmi3SetContinuousStates,                                                                      \
    (fmi3Instance instance, const fmi3Float64 continuousStates[], size_t nContinuousStates))                  \
  X(fmi3Status, fmi3GetContinuousStateDerivatives,                                                            \
    (fmi3Instance instance, fmi3Float64 derivatives[], size_t nContinuousStates))                             \
  X(fmi3Status, fmi3GetEventIndicators, (fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators)) \
  X(fmi3Status, fmi3GetContinuousStates,                                                                      \
    (fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates))                        \
  X(fmi3Status, fmi3GetNominalsOfContinuousStates,                                                            \
    (fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates))                                \
  X(fmi3Status, fmi3GetNumberOfEventIndicators, (fmi3Instance instance, size_t* nEventIndicators))            \
  X(fmi3Status, fmi3GetNumberOfContinuousStates, (fmi3Instance instance, size_t* nContinuousStates))          \
  /* Co-Simulation */                                                                                         \
  X(fmi3Status, fmi3EnterStepMode, (fmi3Instance instance))                                                   \
  X(fmi3Status, fmi3GetOutputDerivatives,                                                                     \
    (FMI3_VR_ARGS, const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues))                           \
  X(fmi3Status, fmi3DoStep,                                                                                   \
    (fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,         \
     fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean* eventHandlingNeeded,                          \
     fmi3Boolean* terminateSimulation, fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime))            \
  /* Scheduled Execution */                                                                                   \
  X(fmi3Status, fmi3ActivateModelPartition,                                                                   \
    (fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64 activationTime))

#ifndef FMI3_FUNCTION_EXPORT
#define FMI3_FUNCTION_EXPORT
#endif

#define FMI3_DECLARE_TYPE(ret, name, params) typedef ret name##TYPE params;
#define FMI3_DECLARE_FUNCTION(ret, name, params) FMI3_FUNCTION_EXPORT ret name params;
FMI3_FUNCTION_LIST(FMI3_DECLARE_TYPE)
FMI3_FUNCTION_LIST(FMI3_DECLARE_FUNCTION)
#undef FMI3_DECLARE_TYPE
#undef FMI3_DECLARE_FUNCTION

#ifdef __cplusplus
}
#endif

#endif
