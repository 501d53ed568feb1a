#include "frontend/sdk_frontend.hpp"

#include <clang/AST/ASTConsumer.h>
#include <clang/AST/ASTContext.h>
#include <clang/AST/Attr.h>
#include <clang/AST/RecursiveASTVisitor.h>
#include <clang/Basic/DiagnosticOptions.h>
#include <clang/Basic/SourceManager.h>
#include <clang/CodeGen/CodeGenAction.h>
#include <clang/Frontend/CompilerInstance.h>
#include <clang/Frontend/CompilerInvocation.h>
#include <clang/Frontend/MultiplexConsumer.h>
#include <clang/Frontend/TextDiagnosticPrinter.h>
#include <clang/Lex/Pragma.h>
#include <clang/Lex/Preprocessor.h>
#include <clang/Lex/PreprocessorOptions.h>
#include <clang/Sema/ParsedAttr.h>
#include <clang/Sema/Sema.h>
#include <fmt/format.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/Support/CrashRecoveryContext.h>
#include <llvm/Support/MemoryBuffer.h>
#include <llvm/Support/raw_ostream.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "frontend/channel_lowering.hpp"
#include "frontend/sdk_prelude.hpp"
#include "frontend/single_work_item.hpp"
#include "support/text_file.hpp"

namespace threefold::model {

// Reports name files as IR debug locations do (frontend/debug_location.hpp): by file name.
std::string SourceLocation::str() const {
  return fmt::format("{}:{}", std::filesystem::path(file).filename().string(), line);
}

uint64_t ChannelInfo::elements() const {
  uint64_t n = 1;
  for (uint64_t e : extents) n *= e;
  return n;
}

std::string ChannelInfo::element_name(uint64_t flat_index) const {
  std::string text = name;
  std::vector<uint64_t> index(extents.size());
  for (size_t d = extents.size(); d-- > 0;) {
    index[d] = flat_index % extents[d];
    flat_index /= extents[d];
  }
  for (uint64_t i : index) text += fmt::format("[{}]", i);
  return text;
}

const KernelInfo* SdkProgram::kernel(const std::string& name) const {
  for (const KernelInfo& k : kernels)
    if (k.name == name) return &k;
  return nullptr;
}

const ChannelInfo* SdkProgram::channel(const std::string& name) const {
  for (const ChannelInfo& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

SdkModule::SdkModule() = default;
SdkModule::SdkModule(SdkModule&&) noexcept = default;
SdkModule& SdkModule::operator=(SdkModule&&) noexcept = default;
SdkModule::~SdkModule() {
  module.reset();  // the module must go before its context
}

namespace {

constexpr const char* annotation_prefix = "threefold.";
constexpr const char* prelude_path = "/threefold/threefold_sdk_prelude.h";

// ------------------------------------------------------------------ the SDK's attributes
// Each attribute clang does not know becomes an annotation with its arguments, so the AST
// visitor below reads it; none is dropped with a warning.
struct SdkAttribute {
  const char* name;
  unsigned required_args, optional_args;
};
constexpr SdkAttribute sdk_attributes[] = {
    // kernels
    {"task", 0, 0},
    {"autorun", 0, 0},
    {"max_global_work_dim", 1, 0},
    {"num_compute_units", 1, 2},
    {"max_work_group_size", 1, 2},
    {"num_simd_work_items", 1, 0},
    {"uses_global_work_offset", 1, 0},
    {"scheduler_target_fmax_mhz", 1, 0},
    // channels
    {"depth", 1, 0},
    {"io", 1, 0},
    // local memories
    {"numbanks", 1, 0},
    {"bankwidth", 1, 0},
    {"singlepump", 0, 0},
    {"doublepump", 0, 0},
    {"register", 0, 0},
    {"memory", 0, 1},
    {"numreadports", 1, 0},
    {"numwriteports", 1, 0},
    {"bank_bits", 1, 7},
    {"merge", 2, 0},
    {"private_copies", 1, 0},
    {"max_replicates", 1, 0},
    {"simple_dual_port", 0, 0},
    {"force_pow2_depth", 1, 0},
    // kernel arguments
    {"intel_host_accessible", 0, 0},
    {"blocking", 0, 0},
    {"buffer_location", 1, 0},
    {"local_mem_size", 1, 0},
};

struct Annotation {
  std::string name;
  std::vector<const clang::Expr*> args;
};
// The SDK attributes of each declaration of the compilation running on this thread (clang's
// annotate attribute cannot carry arguments it has not evaluated itself).
using AttributeTable = std::map<const clang::Decl*, std::vector<Annotation>>;
}  // namespace
}  // namespace threefold::model

// One table per compilation and process, whatever copies of this file the process holds: the
// threefold binary and the OpenCL platform it may load (`run --target pocl` with the platform's
// loader) both register these attributes, and clang's registry (in libclang-cpp) gives every
// compilation the first copy's handlers. Both export this name (the threefold binary's link
// options, host/platform/threefold_opencl.map), so the platform's copy uses the binary's.
extern "C" {
__attribute__((visibility("default"))) thread_local void* threefold_sdk_attribute_table = nullptr;
}

namespace threefold::model {
namespace {

template <size_t Index>
struct SdkAttributeInfo : clang::ParsedAttrInfo {
  clang::ParsedAttrInfo::Spelling spellings[1];
  SdkAttributeInfo() {
    const SdkAttribute& a = sdk_attributes[Index];
    spellings[0] = {clang::ParsedAttr::AS_GNU, a.name};
    Spellings = spellings;
    NumArgs = a.required_args;
    OptArgs = a.optional_args;
  }
  AttrHandling handleDeclAttribute(clang::Sema& sema, clang::Decl* decl,
                                   const clang::ParsedAttr& attr) const override {
    llvm::SmallVector<clang::Expr*, 4> args;
    for (unsigned i = 0; i < attr.getNumArgs(); ++i) {
      if (attr.isArgIdent(i)) {
        const unsigned id = sema.getDiagnostics().getCustomDiagID(
            clang::DiagnosticsEngine::Error, "argument %0 of '%1' must be a constant expression");
        sema.Diag(attr.getLoc(), id) << (i + 1) << sdk_attributes[Index].name;
        return AttributeNotApplied;
      }
      args.push_back(attr.getArgAsExpr(i));
    }
    auto* table = static_cast<AttributeTable*>(threefold_sdk_attribute_table);
    if (!table) return AttributeNotApplied;
    (*table)[decl].push_back(
        {sdk_attributes[Index].name, std::vector<const clang::Expr*>(args.begin(), args.end())});
    return AttributeApplied;
  }
};

// Constructed in place (a registry entry links itself into clang's list and must not move).
template <size_t... I>
struct Registrations : clang::ParsedAttrInfoRegistry::Add<SdkAttributeInfo<I>>... {
  Registrations()
      : clang::ParsedAttrInfoRegistry::Add<SdkAttributeInfo<I>>(sdk_attributes[I].name, "")... {}
};
template <size_t... I>
Registrations<I...> make_registrations(std::index_sequence<I...>);
// Registered once per process (clang's plugin registry), when this file is linked.
const decltype(make_registrations(
    std::make_index_sequence<std::size(sdk_attributes)>())) registered_attributes;

// ------------------------------------------------------------------ the SDK's loop pragmas
class LoopPragmaHandler : public clang::PragmaHandler {
 public:
  LoopPragmaHandler(const char* name, std::vector<LoopPragma>* into)
      : clang::PragmaHandler(name), into_(into) {}
  void HandlePragma(clang::Preprocessor& pp, clang::PragmaIntroducer,
                    clang::Token& first) override {
    LoopPragma pragma;
    pragma.name = getName().str();
    const clang::PresumedLoc loc = pp.getSourceManager().getPresumedLoc(first.getLocation());
    if (loc.isValid()) pragma.location = {loc.getFilename(), loc.getLine(), loc.getColumn()};
    // aoc's loop pragmas count cycles, iterations or distances: one non-negative integer
    // literal, never the first number of an expression nor the absolute value of a negative one.
    bool refused = false;
    const auto refuse = [&](const clang::Token& at, unsigned id) {
      if (refused) return;
      refused = true;
      pp.Diag(at.getLocation(), id) << pragma.name;
    };
    auto& diagnostics = pp.getDiagnostics();
    const unsigned negative = diagnostics.getCustomDiagID(
        clang::DiagnosticsEngine::Error, "the value of '#pragma %0' must not be negative");
    const unsigned not_a_literal = diagnostics.getCustomDiagID(
        clang::DiagnosticsEngine::Error, "the value of '#pragma %0' must be one integer literal");
    clang::Token token;
    pp.Lex(token);
    while (token.isNot(clang::tok::eod)) {
      const bool arithmetic = token.isOneOf(clang::tok::minus, clang::tok::plus, clang::tok::star,
                                            clang::tok::slash, clang::tok::percent);
      if (token.is(clang::tok::minus) && !pragma.value) {
        refuse(token, negative);
      } else if (pragma.value && (arithmetic || token.is(clang::tok::numeric_constant))) {
        refuse(token, not_a_literal);
      } else if (token.is(clang::tok::numeric_constant) && !pragma.value) {
        const std::string text = pp.getSpelling(token);
        try {
          pragma.value = std::stoll(text, nullptr, 0);
        } catch (const std::exception&) {
        }
      }
      pp.Lex(token);
    }
    into_->push_back(pragma);
  }

 private:
  std::vector<LoopPragma>* into_;
};

constexpr const char* sdk_loop_pragmas[] = {"ii",
                                            "ivdep",
                                            "loop_coalesce",
                                            "max_concurrency",
                                            "disable_loop_pipelining",
                                            "nofusion",
                                            "max_interleaving",
                                            "speculated_iterations"};

// ------------------------------------------------------------------ diagnostics
// clang's own printer, less the warnings the SDK's dialect makes legitimate.
class SdkDiagnostics : public clang::DiagnosticConsumer {
 public:
  SdkDiagnostics(llvm::raw_ostream& out, clang::DiagnosticOptions* options)
      : printer_(out, options) {}
  void BeginSourceFile(const clang::LangOptions& lang, const clang::Preprocessor* pp) override {
    printer_.BeginSourceFile(lang, pp);
  }
  void EndSourceFile() override { printer_.EndSourceFile(); }
  void HandleDiagnostic(clang::DiagnosticsEngine::Level level,
                        const clang::Diagnostic& info) override {
    llvm::SmallString<256> message;
    info.FormatDiagnostic(message);
    const llvm::StringRef text = message;
    // aoc accepts `#pragma OPENCL EXTENSION cl_intel_channels : enable;`
    if (level == clang::DiagnosticsEngine::Warning &&
        (text.contains("extra tokens at end of '#pragma OPENCL EXTENSION'") ||
         (text.contains("does not require pragma") &&
          (text.contains("cl_intel_channels") || text.contains("cl_altera_channels")))))
      return;
    if (level >= clang::DiagnosticsEngine::Error &&
        text.contains("non-kernel function variable cannot be declared in local address space") &&
        info.getLocation().isValid() && info.hasSourceManager()) {
      helper_locals_.push_back(info.getSourceManager().getFileLoc(info.getLocation()));
      helper_local_manager_ = &info.getSourceManager();
    }
    clang::DiagnosticConsumer::HandleDiagnostic(level, info);
    printer_.HandleDiagnostic(level, info);
  }
  // Where clang refused a __local array declared in a helper function.
  std::vector<clang::SourceLocation> helper_locals_;
  const clang::SourceManager* helper_local_manager_ = nullptr;

 private:
  clang::TextDiagnosticPrinter printer_;
};

// ------------------------------------------------------------------ what the file declares
SourceLocation location_of(const clang::SourceManager& sm, clang::SourceLocation loc) {
  const clang::PresumedLoc p = sm.getPresumedLoc(sm.getFileLoc(loc));
  if (p.isInvalid()) return {};
  return {p.getFilename(), p.getLine(), p.getColumn()};
}

std::vector<Annotation> annotations_of(const clang::Decl* decl) {
  std::vector<Annotation> found;
  const auto* table = static_cast<const AttributeTable*>(threefold_sdk_attribute_table);
  if (table)
    if (const auto it = table->find(decl->getCanonicalDecl()); it != table->end())
      found = it->second;
  if (table && decl->getCanonicalDecl() != decl)
    if (const auto it = table->find(decl); it != table->end())
      found.insert(found.end(), it->second.begin(), it->second.end());
  for (const auto* attr : decl->specific_attrs<clang::AnnotateAttr>()) {
    const llvm::StringRef text = attr->getAnnotation();
    if (!text.startswith(annotation_prefix)) continue;
    Annotation a{text.drop_front(std::strlen(annotation_prefix)).str(), {}};
    for (const clang::Expr* e : attr->args()) a.args.push_back(e);
    found.push_back(std::move(a));
  }
  return found;
}

class ProgramCollector : public clang::ASTConsumer,
                         public clang::RecursiveASTVisitor<ProgramCollector> {
 public:
  explicit ProgramCollector(SdkProgram* program) : program_(program) {}

  void HandleTranslationUnit(clang::ASTContext& context) override {
    context_ = &context;
    // A program clang refused is not collected: its declarations may be invalid.
    if (context.getDiagnostics().hasErrorOccurred()) return;
    // fail() throws, and is caught here: an exception must never unwind through clang's own
    // frames (built without exceptions, they skip their clean-ups and leave the preprocessor
    // to crash in its destructor). The error goes out as one of clang's diagnostics.
    try {
      TraverseDecl(context.getTranslationUnitDecl());
    } catch (const CollectorError& e) {
      auto& diagnostics = context.getDiagnostics();
      diagnostics.Report(e.loc, diagnostics.getCustomDiagID(clang::DiagnosticsEngine::Error, "%0"))
          << e.message;
    }
  }

  bool VisitFunctionDecl(clang::FunctionDecl* f) {
    const auto& sm = context_->getSourceManager();
    if (in_system_or_prelude(f->getLocation())) return true;
    if (f->doesThisDeclarationHaveABody() && in_c_model(f->getLocation())) {
      if (f->hasAttr<clang::OpenCLKernelAttr>())
        fail(f->getLocation(), "a C model defines HDL library functions, not kernels");
      program_->modelled_functions.push_back(
          {f->getNameAsString(), location_of(sm, f->getLocation())});
      return true;
    }
    if (f->hasAttr<clang::OpenCLKernelAttr>() && f->doesThisDeclarationHaveABody()) {
      program_->kernels.push_back(kernel_info(*f));
    } else if (!f->isDefined() && f->isUsed() && !f->getBuiltinID()) {
      program_->external_functions.push_back(
          {f->getNameAsString(), location_of(sm, f->getLocation())});
    }
    return true;
  }

  bool VisitVarDecl(clang::VarDecl* v) {
    if (in_system_or_prelude(v->getLocation()) || llvm::isa<clang::ParmVarDecl>(v)) return true;
    const auto found = annotations_of(v);
    const bool is_channel = std::any_of(found.begin(), found.end(),
                                        [](const Annotation& a) { return a.name == "channel"; });
    if (is_channel) {
      program_->channels.push_back(channel_info(*v, found));
      return true;
    }
    if (found.empty()) return true;
    const auto* function =
        llvm::dyn_cast_or_null<clang::FunctionDecl>(v->getParentFunctionOrMethod());
    MemoryAttributes memory{v->getNameAsString(),
                            function ? function->getNameAsString() : "",
                            location_of(context_->getSourceManager(), v->getLocation()),
                            {}};
    for (const Annotation& a : found) {
      std::vector<int64_t> values;
      for (const clang::Expr* e : a.args)
        if (auto value = integer(e)) values.push_back(*value);
      // Programming Guide 683342, 12.2: the banks and their width are powers of two.
      if ((a.name == "numbanks" || a.name == "bankwidth") &&
          (values.empty() || values[0] < 1 || (values[0] & (values[0] - 1)) != 0))
        fail(a.args.empty() ? v->getLocation() : a.args[0]->getExprLoc(),
             fmt::format("{} must be a power of two greater than 0", a.name));
      memory.attributes[a.name] = values;
    }
    program_->memories.push_back(memory);
    return true;
  }

 private:
  bool in_system_or_prelude(clang::SourceLocation loc) const {
    const auto& sm = context_->getSourceManager();
    if (sm.isInSystemHeader(loc)) return true;
    const clang::PresumedLoc p = sm.getPresumedLoc(sm.getFileLoc(loc));
    if (p.isInvalid()) return true;
    const llvm::StringRef file = p.getFilename();
    return file == prelude_path || file.endswith("opencl-c.h") || file.endswith("opencl-c-base.h");
  }

  bool in_c_model(clang::SourceLocation loc) const {
    const auto& sm = context_->getSourceManager();
    const clang::PresumedLoc p = sm.getPresumedLoc(sm.getFileLoc(loc));
    if (p.isInvalid()) return false;
    return std::find(program_->c_models.begin(), program_->c_models.end(), p.getFilename()) !=
           program_->c_models.end();
  }

  std::optional<int64_t> integer(const clang::Expr* e) const {
    clang::Expr::EvalResult result;
    if (e->isValueDependent() || !e->EvaluateAsInt(result, *context_)) return std::nullopt;
    return result.Val.getInt().getExtValue();
  }

  struct CollectorError {
    clang::SourceLocation loc;
    std::string message;
  };
  [[noreturn]] void fail(clang::SourceLocation loc, const std::string& message) const {
    throw CollectorError{loc, message};
  }

  int64_t integer_arg(const Annotation& a, size_t i, clang::SourceLocation loc) const {
    if (i >= a.args.size()) fail(loc, fmt::format("'{}' needs an argument", a.name));
    const auto value = integer(a.args[i]);
    if (!value)
      fail(a.args[i]->getExprLoc(), fmt::format("'{}' needs an integer constant", a.name));
    return *value;
  }

  KernelInfo kernel_info(const clang::FunctionDecl& f) {
    const auto& sm = context_->getSourceManager();
    KernelInfo k;
    k.name = f.getNameAsString();
    k.location = location_of(sm, f.getLocation());
    for (const Annotation& a : annotations_of(&f)) {
      if (a.name == "task") {
        k.task = true;
      } else if (a.name == "autorun") {
        k.autorun = true;
      } else if (a.name == "max_global_work_dim") {
        k.max_global_work_dim = int(integer_arg(a, 0, f.getLocation()));
      } else if (a.name == "num_compute_units") {
        for (size_t i = 0; i < a.args.size(); ++i) {
          const int64_t n = integer_arg(a, i, f.getLocation());
          if (n < 1) fail(a.args[i]->getExprLoc(), "num_compute_units must be at least 1");
          k.compute_units[i] = int(n);
        }
      } else if (a.name == "max_work_group_size") {
        uint64_t total = 1;
        for (size_t i = 0; i < a.args.size(); ++i)
          total *= uint64_t(integer_arg(a, i, f.getLocation()));
        k.max_work_group_size = total;
      } else if (a.name == "num_simd_work_items") {
        k.simd_work_items = int(integer_arg(a, 0, f.getLocation()));
        if (k.simd_work_items != 1 && k.simd_work_items != 2 && k.simd_work_items != 4 &&
            k.simd_work_items != 8 && k.simd_work_items != 16)
          fail(a.args[0]->getExprLoc(), "num_simd_work_items must be 1, 2, 4, 8 or 16");
      } else if (a.name == "scheduler_target_fmax_mhz") {
        const int64_t mhz = integer_arg(a, 0, f.getLocation());
        if (mhz < 1 || mhz > 10000)
          fail(a.args[0]->getExprLoc(), "scheduler_target_fmax_mhz must be 1 to 10000 (MHz)");
        k.scheduler_target_fmax_mhz = int(mhz);
      }
    }
    if (const auto* reqd = f.getAttr<clang::ReqdWorkGroupSizeAttr>())
      k.reqd_work_group_size =
          std::vector<uint64_t>{reqd->getXDim(), reqd->getYDim(), reqd->getZDim()};
    if (k.autorun && f.getNumParams() > 0)
      fail(f.getLocation(), fmt::format("autorun kernel '{}' cannot have arguments", k.name));
    for (const clang::ParmVarDecl* p : f.parameters()) k.params.push_back(param_info(*p));
    return k;
  }

  KernelParam param_info(const clang::ParmVarDecl& p) {
    KernelParam param;
    param.name = p.getNameAsString();
    const clang::QualType type = p.getType();
    param.type = type.getAsString(context_->getPrintingPolicy());
    for (const Annotation& a : annotations_of(&p)) {
      if (a.name == "intel_host_accessible") param.host_pipe = true;
      if (a.name == "local_mem_size") {
        const int64_t bytes = integer_arg(a, 0, p.getLocation());
        if (bytes < 1) fail(a.args[0]->getExprLoc(), "local_mem_size must be at least 1 byte");
        param.local_mem_size_bytes = uint64_t(bytes);
      }
    }
    if (const auto* pipe = type->getAs<clang::PipeType>()) {
      param.kind = KernelParam::Kind::pipe;
      param.read_only_pipe = pipe->isReadOnly();
      param.pointee_type = pipe->getElementType().getAsString(context_->getPrintingPolicy());
      param.pointee_bytes =
          uint64_t(context_->getTypeSizeInChars(pipe->getElementType()).getQuantity());
    } else if (type->isPointerType()) {
      const clang::QualType pointee = type->getPointeeType();
      switch (pointee.getAddressSpace()) {
        case clang::LangAS::opencl_constant:
          param.kind = KernelParam::Kind::constant_pointer;
          break;
        case clang::LangAS::opencl_local:
          param.kind = KernelParam::Kind::local_pointer;
          break;
        default:
          param.kind = KernelParam::Kind::global_pointer;
      }
      param.pointee_type = pointee.getUnqualifiedType().getAsString(context_->getPrintingPolicy());
      param.pointee_bytes = pointee->isIncompleteType()
                                ? 1
                                : uint64_t(context_->getTypeSizeInChars(pointee).getQuantity());
    } else {
      param.kind = KernelParam::Kind::scalar;
      param.value_bytes = uint64_t(context_->getTypeSizeInChars(type).getQuantity());
    }
    return param;
  }

  ChannelInfo channel_info(const clang::VarDecl& v, const std::vector<Annotation>& found) {
    ChannelInfo c;
    c.name = v.getNameAsString();
    c.location = location_of(context_->getSourceManager(), v.getLocation());
    clang::QualType type = v.getType();
    while (const auto* array = context_->getAsConstantArrayType(type)) {
      c.extents.push_back(array->getSize().getZExtValue());
      type = array->getElementType();
    }
    if (type->isArrayType()) fail(v.getLocation(), "a channel array needs constant sizes");
    type = context_->removeAddrSpaceQualType(type.getUnqualifiedType());
    c.payload_type = type.getAsString(context_->getPrintingPolicy());
    c.payload_bytes = uint64_t(context_->getTypeSizeInChars(type).getQuantity());
    for (const Annotation& a : found) {
      if (a.name == "depth") {
        const int64_t depth = integer_arg(a, 0, v.getLocation());
        if (depth < 0) fail(v.getLocation(), fmt::format("channel {}: negative depth", c.name));
        c.depth = int(depth);
      } else if (a.name == "io") {
        const auto* text =
            a.args.empty() ? nullptr
                           : llvm::dyn_cast<clang::StringLiteral>(a.args[0]->IgnoreParenCasts());
        if (!text) fail(v.getLocation(), "io(...) needs the interface's name as a string");
        c.io = text->getString().str();
      } else if (a.name != "channel") {
        fail(v.getLocation(), fmt::format("attribute '{}' does not apply to a channel", a.name));
      }
    }
    return c;
  }

  SdkProgram* program_;
  clang::ASTContext* context_ = nullptr;
};

class SdkAction : public clang::EmitLLVMOnlyAction {
 public:
  SdkAction(llvm::LLVMContext* context, SdkProgram* program)
      : clang::EmitLLVMOnlyAction(context), program_(program) {}

 protected:
  std::unique_ptr<clang::ASTConsumer> CreateASTConsumer(clang::CompilerInstance& ci,
                                                        llvm::StringRef file) override {
    std::vector<std::unique_ptr<clang::ASTConsumer>> consumers;
    consumers.push_back(std::make_unique<ProgramCollector>(program_));
    consumers.push_back(clang::EmitLLVMOnlyAction::CreateASTConsumer(ci, file));
    return std::make_unique<clang::MultiplexConsumer>(std::move(consumers));
  }
  bool BeginSourceFileAction(clang::CompilerInstance& ci) override {
    for (const char* name : sdk_loop_pragmas)
      ci.getPreprocessor().AddPragmaHandler(new LoopPragmaHandler(name, &program_->loop_pragmas));
    return clang::EmitLLVMOnlyAction::BeginSourceFileAction(ci);
  }

 private:
  SdkProgram* program_;
};

std::string read_file(const std::filesystem::path& path) {
  try {
    return read_text_file(path);
  } catch (const std::runtime_error&) {
    throw FrontendError(fmt::format("{}: cannot read the kernel file", path.string()));
  }
}

struct Attempt {
  std::unique_ptr<llvm::LLVMContext> context;
  std::unique_ptr<llvm::Module> module;
  SdkProgram program;
  std::string diagnostics;
  bool failed = false;
  std::vector<std::pair<std::string, unsigned>> helper_locals;  // file, offset
};

Attempt compile_once(const SdkSource& source,
                     const std::map<std::string, std::string>& replaced_files) {
  Attempt attempt;
  attempt.context = std::make_unique<llvm::LLVMContext>();
  attempt.program.source = source.file;
  for (const auto& model : source.c_models)
    attempt.program.c_models.push_back(
        std::filesystem::absolute(model).lexically_normal().string());
  llvm::raw_string_ostream out(attempt.diagnostics);
  // On the heap, to be left undestroyed after a crash of clang's (below).
  auto ci_owner = std::make_unique<clang::CompilerInstance>();
  clang::CompilerInstance& ci = *ci_owner;
  llvm::IntrusiveRefCntPtr<clang::DiagnosticOptions> diag_options = new clang::DiagnosticOptions;
  diag_options->ShowColors = false;
  auto* consumer = new SdkDiagnostics(out, diag_options.get());
  ci.createDiagnostics(consumer, true);
  ci.setVerboseOutputStream(out);  // "N errors generated." goes with the diagnostics

  std::vector<std::string> args = {
      "-triple", "spir64-unknown-unknown", "-x", "cl", "-cl-std=CL2.0", "-finclude-default-header",
      "-fdeclare-opencl-builtins", "-resource-dir", THREEFOLD_CLANG_RESOURCE_DIR, "-O0",
      "-disable-O0-optnone", "-debug-info-kind=line-tables-only", "-dwarf-version=4",
      "-cl-kernel-arg-info", "-cl-ext=+cl_intel_channels,+cl_altera_channels",
      "-fgnuc-version=4.2.1", "-ferror-limit", "20",
      // A misspelt pragma (`#pragma iii 2`) is otherwise dropped
      // in silence: the SDK's own are handled above or by clang.
      "-Wunknown-pragmas", "-include", prelude_path};
  for (const auto& [name, value] : source.defines)
    args.push_back(value.empty() ? "-D" + name : "-D" + name + "=" + value);
  for (const std::string& model : attempt.program.c_models) {
    args.push_back("-include");
    args.push_back(model);
  }
  args.push_back("-I" + source.file.parent_path().string());
  for (const auto& dir : source.include_dirs) args.push_back("-I" + dir.string());
  args.push_back(source.file.string());
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  if (!clang::CompilerInvocation::CreateFromArgs(ci.getInvocation(), argv, ci.getDiagnostics())) {
    out.flush();
    throw FrontendError("threefold: bad front-end options:\n" + attempt.diagnostics);
  }
  // The diagnostics engine was made before the options: their -W flags apply from here.
  clang::ProcessWarningOptions(ci.getDiagnostics(), ci.getDiagnosticOpts());
  ci.getPreprocessorOpts().addRemappedFile(
      prelude_path, llvm::MemoryBuffer::getMemBufferCopy(sdk_prelude_text, prelude_path).release());
  for (const auto& [file, text] : replaced_files)
    ci.getPreprocessorOpts().addRemappedFile(
        file, llvm::MemoryBuffer::getMemBufferCopy(text, file).release());
  ci.getFrontendOpts().DisableFree = false;

  auto action_owner = std::make_unique<SdkAction>(attempt.context.get(), &attempt.program);
  SdkAction& action = *action_owner;
  AttributeTable attributes;
  threefold_sdk_attribute_table = &attributes;
  struct Reset {
    ~Reset() { threefold_sdk_attribute_table = nullptr; }
  } reset;
  // clang 15 itself crashes on some malformed input (e.g. `#pragma unroll` then another pragma
  // at the end of an unclosed function: tests/fuzz/regressions/frontend/). Its own driver runs
  // cc1 under a CrashRecoveryContext; so do we, and report the crash instead of dying with it.
  // After a crash clang's objects are in an unknown state: they are left undestroyed.
  llvm::CrashRecoveryContext::Enable();
  llvm::CrashRecoveryContext recovery;
  bool ok = false;
  if (!recovery.RunSafely([&] { ok = ci.ExecuteAction(action); })) {  // throws nothing
    out.flush();
    // Kept reachable to the end (a leak checker would report them otherwise), never destroyed.
    static auto* after_clang_crash = new std::vector<const void*>;
    after_clang_crash->insert(
        after_clang_crash->end(),
        {attempt.context.release(), ci_owner.release(), action_owner.release()});
    throw FrontendError(fmt::format(
        "{}: clang 15's parser crashed on this file (a bug of clang's, which aoc's own parser "
        "may not share; look for an unfinished construct near the end of the file or before a "
        "pragma){}{}",
        source.file.string(), attempt.diagnostics.empty() ? "" : "; clang said before it:\n",
        attempt.diagnostics));
  }
  out.flush();
  attempt.failed = !ok || ci.getDiagnostics().hasErrorOccurred();
  if (!attempt.failed) attempt.module = action.takeModule();
  if (consumer->helper_local_manager_) {
    const auto& sm = *consumer->helper_local_manager_;
    for (clang::SourceLocation loc : consumer->helper_locals_) {
      const auto [file_id, offset] = sm.getDecomposedLoc(loc);
      if (const auto* entry = sm.getFileEntryForID(file_id))
        attempt.helper_locals.emplace_back(entry->getName().str(), offset);
    }
  }
  return attempt;
}

// aoc inlines helpers, so a __local array declared in one is the caller's on-chip memory;
// clang refuses it under every CL version. Rewritten to a function-scope static __global
// array (which CL 2.0 allows): one instance per program, which is what a single-work-item
// kernel's local memory is; the estimator prices any non-argument memory as on-chip.
bool rewrite_helper_locals(const Attempt& attempt, std::map<std::string, std::string>& files) {
  bool changed = false;
  for (const auto& [file, offset] : attempt.helper_locals) {
    auto [it, fresh] = files.try_emplace(file);
    if (fresh) it->second = read_file(file);
    std::string& text = it->second;
    // The keyword is the nearest `__local` or `local` before the declared name on its line.
    const size_t line_start = text.rfind('\n', offset == 0 ? 0 : offset - 1);
    const size_t from = line_start == std::string::npos ? 0 : line_start + 1;
    for (const char* keyword : {"__local", "local"}) {
      const size_t at = text.rfind(keyword, offset);
      if (at == std::string::npos || at < from) continue;
      const size_t end = at + std::strlen(keyword);
      const bool word_start =
          at == 0 || !(std::isalnum(uint8_t(text[at - 1])) || text[at - 1] == '_');
      const bool word_end =
          end >= text.size() || !(std::isalnum(uint8_t(text[end])) || text[end] == '_');
      if (!word_start || !word_end) continue;
      text.replace(at, std::strlen(keyword), "static __global");
      changed = true;
      break;
    }
  }
  return changed;
}

}  // namespace

SdkModule compile_sdk_source(const SdkSource& given) {
  // A bare file name gets "./": clang names the main file by the path it was given, and the
  // kernels are found by comparing locations against it.
  SdkSource source = given;
  if (!source.file.has_parent_path()) source.file = std::filesystem::path(".") / source.file;
  if (!std::filesystem::exists(source.file))
    throw FrontendError(fmt::format("{}: no such kernel file", given.file.string()));
  for (const auto& model : source.c_models)
    if (!std::filesystem::is_regular_file(model))
      throw FrontendError(fmt::format("{}: no such C model file", model.string()));
  std::map<std::string, std::string> replaced;
  Attempt attempt = compile_once(source, replaced);
  if (attempt.failed && !attempt.helper_locals.empty() &&
      rewrite_helper_locals(attempt, replaced)) {
    Attempt second = compile_once(source, replaced);
    if (!second.failed || second.helper_locals.empty()) attempt = std::move(second);
  }
  if (attempt.failed) {
    std::string text = attempt.diagnostics;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    throw FrontendError(text.empty() ? fmt::format("{}: the front end failed", source.file.string())
                                     : text);
  }
  SdkModule result;
  result.context = std::move(attempt.context);
  result.module = std::move(attempt.module);
  result.program = std::move(attempt.program);
  result.warnings = attempt.diagnostics;
  result.rewritten_files = std::move(replaced);
  lower_channel_calls(*result.module, result.program);
  infer_single_work_items(*result.module, result.program);
  return result;
}

std::vector<std::string> missing_c_models(const SdkProgram& program) {
  std::vector<std::string> messages;
  for (const ExternalFunction& f : program.external_functions)
    messages.push_back(fmt::format(
        "{}: {} is declared but defined nowhere: an HDL library function (an RTL block with an "
        "OpenCL declaration) runs here only from its C model, an OpenCL C file defining it "
        "(--c-model FILE, or c_models: in a testbench file)",
        f.location.str(), f.name));
  return messages;
}

}  // namespace threefold::model
