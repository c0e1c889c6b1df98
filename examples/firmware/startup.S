/* startup.S: vector table and reset handler for a Cortex-M on QEMU's mps2-an386 (and -an385).
 * Enables the FPU (when built for one), copies .data, zeroes .bss, opens the semihosting stdio
 * of librdimon, runs the constructors and main, and exits through semihosting with main's
 * status. A fault exits QEMU with status 1 instead of hanging. */
    .syntax unified
    .thumb

    .section .vectors, "a"
    .align 2
    .globl __vectors
__vectors:
    .word __stack_top
    .word Reset_Handler
    .rept 14
    .word Fault_Handler
    .endr

    .text
    .thumb_func
    .globl Reset_Handler
    .type Reset_Handler, %function
Reset_Handler:
#if defined(__ARM_FP) && __ARM_FP
    /* CPACR (0xE000ED88): CP10 and CP11 full access, else the first VFP instruction faults. */
    ldr r0, =0xE000ED88
    ldr r1, [r0]
    orr r1, r1, #(0xF << 20)
    str r1, [r0]
    dsb
    isb
#endif
    /* .data from its load address in CODE to RAM */
    ldr r0, =__data_load
    ldr r1, =__data_start
    ldr r2, =__data_end
1:  cmp r1, r2
    bhs 2f
    ldr r3, [r0], #4
    str r3, [r1], #4
    b 1b
2:  /* .bss zeroed */
    ldr r1, =__bss_start__
    ldr r2, =__bss_end__
    movs r3, #0
3:  cmp r1, r2
    bhs 4f
    str r3, [r1], #4
    b 3b
4:  bl initialise_monitor_handles
    bl __libc_init_array
    bl main
    bl exit
5:  b 5b
    .size Reset_Handler, . - Reset_Handler

    /* Without crti/crtn (-nostartfiles) newlib's __libc_init_array/__libc_fini_array need these. */
    .thumb_func
    .globl _init
    .type _init, %function
_init:
    bx lr
    .thumb_func
    .globl _fini
    .type _fini, %function
_fini:
    bx lr

    /* Any fault: semihosting SYS_EXIT with ADP_Stopped_RunTimeErrorUnknown (QEMU status 1). */
    .thumb_func
    .globl Fault_Handler
    .type Fault_Handler, %function
Fault_Handler:
    movs r0, #0x18
    ldr r1, =0x20023
    bkpt 0xab
6:  b 6b
    .size Fault_Handler, . - Fault_Handler

    .ltorg
