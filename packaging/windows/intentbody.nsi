; The Windows installer of the IntentBody layer (NSIS 3, `makensis`; scripts/check-wine builds it
; and runs it under Wine). Installs the layer DLL, its manifest, the default config beside the DLL
; and the shipped models into Program Files\IntentBody, and registers the manifest as an implicit
; API layer the way the OpenXR loader finds one on Windows: a value named by the manifest's full
; path, DWORD 0, under HKLM\SOFTWARE\Khronos\OpenXR\1\ApiLayers\Implicit. The uninstaller removes
; the value, the Add/Remove Programs entry and every file the installer put there.
;
;   makensis -DSTAGE=<cmake --install of a Windows build> -DVERSION=0.1.0 -DOUTFILE=setup.exe intentbody.nsi
; Silent: setup.exe /S (install), "Program Files\IntentBody\uninstall.exe" /S (uninstall).
!ifndef STAGE
  !error "pass -DSTAGE=<folder of cmake --install --prefix STAGE of the Windows build>"
!endif
!ifndef VERSION
  !define VERSION 0.1.0
!endif
!ifndef OUTFILE
  !define OUTFILE intentbody-setup.exe
!endif

Unicode true
Target amd64-unicode            ; a 64-bit installer: the layer is a 64-bit DLL for 64-bit apps
Name "IntentBody ${VERSION}"
OutFile "${OUTFILE}"
InstallDir "$PROGRAMFILES64\IntentBody"
RequestExecutionLevel admin     ; HKLM and Program Files
SetCompressor /SOLID lzma
ShowInstDetails show
ShowUninstDetails show

!define IMPLICIT_KEY "SOFTWARE\Khronos\OpenXR\1\ApiLayers\Implicit"
!define UNINSTALL_KEY "Software\Microsoft\Windows\CurrentVersion\Uninstall\IntentBody"

Page directory
Page instfiles
UninstPage uninstConfirm
UninstPage instfiles

Section "IntentBody layer"
  SetRegView 64
  SetOutPath "$INSTDIR"
  File "${STAGE}/XrApiLayer_intentbody.dll"
  File "${STAGE}/XrApiLayer_intentbody.json"
  File "${STAGE}/intentbody.json"
  SetOutPath "$INSTDIR\models"
  File "${STAGE}/models/seated-intent.safetensors"
  File "${STAGE}/models/standing-direct.safetensors"
  WriteRegDWORD HKLM "${IMPLICIT_KEY}" "$INSTDIR\XrApiLayer_intentbody.json" 0
  WriteUninstaller "$INSTDIR\uninstall.exe"
  WriteRegStr HKLM "${UNINSTALL_KEY}" "DisplayName" "IntentBody (OpenXR full-body layer)"
  WriteRegStr HKLM "${UNINSTALL_KEY}" "DisplayVersion" "${VERSION}"
  WriteRegStr HKLM "${UNINSTALL_KEY}" "Publisher" "IntentBody"
  WriteRegStr HKLM "${UNINSTALL_KEY}" "InstallLocation" "$INSTDIR"
  WriteRegStr HKLM "${UNINSTALL_KEY}" "UninstallString" '"$INSTDIR\uninstall.exe"'
  WriteRegStr HKLM "${UNINSTALL_KEY}" "QuietUninstallString" '"$INSTDIR\uninstall.exe" /S'
  WriteRegDWORD HKLM "${UNINSTALL_KEY}" "NoModify" 1
  WriteRegDWORD HKLM "${UNINSTALL_KEY}" "NoRepair" 1
SectionEnd

Section "Uninstall"
  SetRegView 64
  DeleteRegValue HKLM "${IMPLICIT_KEY}" "$INSTDIR\XrApiLayer_intentbody.json"
  DeleteRegKey HKLM "${UNINSTALL_KEY}"
  Delete "$INSTDIR\models\seated-intent.safetensors"
  Delete "$INSTDIR\models\standing-direct.safetensors"
  RMDir "$INSTDIR\models"
  Delete "$INSTDIR\XrApiLayer_intentbody.dll"
  Delete "$INSTDIR\XrApiLayer_intentbody.json"
  Delete "$INSTDIR\intentbody.json"
  Delete "$INSTDIR\uninstall.exe"
  RMDir "$INSTDIR"                ; only if empty: a user's own files there stay
SectionEnd
