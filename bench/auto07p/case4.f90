!------------------------------------------------------------------------------
!   case4 : the three-link swimmer of the paper's case 4 (docs/model.md), written
!           for AUTO-07p to time against swimcont (docs/benchmarks.md, "Against
!           AUTO-07p"); bench/case4_same_job_as_auto.yaml is swimcont's side.
!
!   Shape equations phidot = H(phi) tau (paper eq. 4): the generalised velocity
!   xi = (v_x, v_y, thetadot, phidot_1, phidot_2) solves R(phi) xi = (0, 0, 0, tau),
!   R = Jt^T Jt + c_n Jn^T Jn + (c_n/12) Jw^T Jw assembled from the link velocity
!   rows of docs/model.md (l = c_t = 1, reference link = middle link, t_i towards
!   the head, chain convention phi_i = theta_{i+1} - theta_i). For the middle
!   reference link the link angles are beta = (-phi_1, 0, phi_2), the joints sit
!   at (1/2, 0) and (-1/2, 0) in body axes, and only the two outer links move
!   with the shape.
!
!   Torques (paper eq. 6): tau_i = A_i sin(omega t) - k_i phi_i. The forcing is
!   made autonomous by the appended oscillator
!       x' = x + omega y - x (x^2 + y^2),   y' = -omega x + y - y (x^2 + y^2),
!   whose attracting cycle is x = sin(omega t), y = cos(omega t); so sin(omega t)
!   is the state U(3), and the only trigonometric calls are cos/sin of phi_1 and
!   phi_2, once per call.
!
!   Derivatives are analytic (JAC=1 in the constants files): differentiating
!   R xi = b gives dxi/dphi_k = R^{-1} (db/dphi_k - dR/dphi_k xi), with
!   dR/dphi_k from the derivatives of the two moving links' rows; every column is
!   one more solve with the same 5x5 Cholesky factor.
!
!   U = (phi_1, phi_2, x, y); PAR(1) = omega, PAR(2:3) = A_1, A_2,
!   PAR(4:5) = k_1, k_2, PAR(6) = c_n / c_t (drag ratio), PAR(11) = period.
!------------------------------------------------------------------------------

      MODULE SWIMMER3
      IMPLICIT NONE
      CONTAINS

!     Rows of the moving links (link 1 at angle b = -phi_1, link 3 at b = phi_2)
!     and their derivatives with respect to b; link 2 has the fixed rows
!     t = (1, 0, 0, 0, 0), n = (0, 1, 0, 0, 0), w = (0, 0, 1, 0, 0).
      SUBROUTINE ROWS(C1,S1,C3,S3,T1,N1,T3,N3,DT1,DN1,DT3,DN3)
      DOUBLE PRECISION, INTENT(IN) :: C1,S1,C3,S3
      DOUBLE PRECISION, INTENT(OUT) :: T1(5),N1(5),T3(5),N3(5)
      DOUBLE PRECISION, INTENT(OUT) :: DT1(5),DN1(5),DT3(5),DN3(5)
!     Link 1 (head): centre (1 + cos b, sin b)/2, hinged at joint 1 (1/2, 0).
      T1 = (/ C1, S1, 0.5D0*S1, 0.D0, 0.D0 /)
      N1 = (/ -S1, C1, 0.5D0*(1.D0+C1), -0.5D0, 0.D0 /)
      DT1 = (/ -S1, C1, 0.5D0*C1, 0.D0, 0.D0 /)
      DN1 = (/ -C1, -S1, -0.5D0*S1, 0.D0, 0.D0 /)
!     Link 3 (tail): centre -(1 + cos b, sin b)/2, hinged at joint 2 (-1/2, 0).
      T3 = (/ C3, S3, -0.5D0*S3, 0.D0, 0.D0 /)
      N3 = (/ -S3, C3, -0.5D0*(1.D0+C3), 0.D0, -0.5D0 /)
      DT3 = (/ -S3, C3, -0.5D0*C3, 0.D0, 0.D0 /)
      DN3 = (/ -C3, -S3, 0.5D0*S3, 0.D0, 0.D0 /)
      END SUBROUTINE ROWS

!     R = sum over links of t t^T + c_n n n^T + (c_n/12) w w^T.
      SUBROUTINE RESISTANCE(CN,T1,N1,T3,N3,R)
      DOUBLE PRECISION, INTENT(IN) :: CN,T1(5),N1(5),T3(5),N3(5)
      DOUBLE PRECISION, INTENT(OUT) :: R(5,5)
      DOUBLE PRECISION W1(5),W3(5)
      INTEGER I,J
      W1 = (/ 0.D0, 0.D0, 1.D0, -1.D0, 0.D0 /)
      W3 = (/ 0.D0, 0.D0, 1.D0, 0.D0, 1.D0 /)
      DO J=1,5
         DO I=1,5
            R(I,J) = T1(I)*T1(J) + T3(I)*T3(J)                         &
                 + CN*(N1(I)*N1(J) + N3(I)*N3(J))                      &
                 + (CN/12.D0)*(W1(I)*W1(J) + W3(I)*W3(J))
         ENDDO
      ENDDO
!     link 2: t = e_1, n = e_2, w = e_3
      R(1,1) = R(1,1) + 1.D0
      R(2,2) = R(2,2) + CN
      R(3,3) = R(3,3) + CN/12.D0
      END SUBROUTINE RESISTANCE

!     In-place Cholesky factor R = L L^T (lower triangle of R holds L).
      SUBROUTINE CHOLESKY(R)
      DOUBLE PRECISION, INTENT(INOUT) :: R(5,5)
      INTEGER I,J,K
      DOUBLE PRECISION S
      DO J=1,5
         S = R(J,J)
         DO K=1,J-1
            S = S - R(J,K)**2
         ENDDO
         R(J,J) = SQRT(S)
         DO I=J+1,5
            S = R(I,J)
            DO K=1,J-1
               S = S - R(I,K)*R(J,K)
            ENDDO
            R(I,J) = S/R(J,J)
         ENDDO
      ENDDO
      END SUBROUTINE CHOLESKY

!     Solve L L^T x = b in place.
      SUBROUTINE SOLVE(L,B)
      DOUBLE PRECISION, INTENT(IN) :: L(5,5)
      DOUBLE PRECISION, INTENT(INOUT) :: B(5)
      INTEGER I,K
      DO I=1,5
         DO K=1,I-1
            B(I) = B(I) - L(I,K)*B(K)
         ENDDO
         B(I) = B(I)/L(I,I)
      ENDDO
      DO I=5,1,-1
         DO K=I+1,5
            B(I) = B(I) - L(K,I)*B(K)
         ENDDO
         B(I) = B(I)/L(I,I)
      ENDDO
      END SUBROUTINE SOLVE

      END MODULE SWIMMER3

      SUBROUTINE FUNC(NDIM,U,ICP,PAR,IJAC,F,DFDU,DFDP)
!     ---------- ----
      USE SWIMMER3
      IMPLICIT NONE
      INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
      DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
      DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
      DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM,NDIM), DFDP(NDIM,*)

      DOUBLE PRECISION PHI1,PHI2,X,Y,OMEGA,A1,A2,K1,K2,CN,SS
      DOUBLE PRECISION C1,S1,C3,S3,R(5,5),XI(5),V(5),H1(5),H2(5)
      DOUBLE PRECISION T1(5),N1(5),T3(5),N3(5),DT1(5),DN1(5),DT3(5),DN3(5)
      DOUBLE PRECISION W1(5),W3(5),A,B,C,D,E,G

      PHI1 = U(1)
      PHI2 = U(2)
      X = U(3)
      Y = U(4)
      OMEGA = PAR(1)
      A1 = PAR(2)
      A2 = PAR(3)
      K1 = PAR(4)
      K2 = PAR(5)
      CN = PAR(6)

!     beta_1 = -phi_1: cos(beta_1) = cos(phi_1), sin(beta_1) = -sin(phi_1)
      C1 = COS(PHI1)
      S1 = -SIN(PHI1)
      C3 = COS(PHI2)
      S3 = SIN(PHI2)
      CALL ROWS(C1,S1,C3,S3,T1,N1,T3,N3,DT1,DN1,DT3,DN3)
      CALL RESISTANCE(CN,T1,N1,T3,N3,R)
      CALL CHOLESKY(R)

      XI = (/ 0.D0, 0.D0, 0.D0, A1*X - K1*PHI1, A2*X - K2*PHI2 /)
      CALL SOLVE(R,XI)

      SS = X**2 + Y**2
      F(1) = XI(4)
      F(2) = XI(5)
      F(3) =  X + OMEGA*Y - X*SS
      F(4) = -OMEGA*X + Y - Y*SS

      IF(IJAC.EQ.0)RETURN

!     H = R^{-1}(0; I): its columns for joints 1 and 2.
      H1 = (/ 0.D0, 0.D0, 0.D0, 1.D0, 0.D0 /)
      H2 = (/ 0.D0, 0.D0, 0.D0, 0.D0, 1.D0 /)
      CALL SOLVE(R,H1)
      CALL SOLVE(R,H2)

!     d/dphi_1 = -d/d(beta_1): dR xi = -(dt (t.xi) + t (dt.xi)
!     + c_n (dn (n.xi) + n (dn.xi))) for link 1; db = -k_1 e_4.
      A = DOT_PRODUCT(T1,XI)
      B = DOT_PRODUCT(DT1,XI)
      C = DOT_PRODUCT(N1,XI)
      D = DOT_PRODUCT(DN1,XI)
      V = DT1*A + T1*B + CN*(DN1*C + N1*D)
      CALL SOLVE(R,V)
      DFDU(1,1) = V(4) - K1*H1(4)
      DFDU(2,1) = V(5) - K1*H1(5)
!     d/dphi_2 = +d/d(beta_3) for link 3; db = -k_2 e_5.
      A = DOT_PRODUCT(T3,XI)
      B = DOT_PRODUCT(DT3,XI)
      C = DOT_PRODUCT(N3,XI)
      D = DOT_PRODUCT(DN3,XI)
      V = DT3*A + T3*B + CN*(DN3*C + N3*D)
      CALL SOLVE(R,V)
      DFDU(1,2) = -V(4) - K2*H2(4)
      DFDU(2,2) = -V(5) - K2*H2(5)
!     d/dx: db = (A_1, A_2) in the joint rows.
      DFDU(1,3) = A1*H1(4) + A2*H2(4)
      DFDU(2,3) = A1*H1(5) + A2*H2(5)
      DFDU(1,4) = 0.D0
      DFDU(2,4) = 0.D0
!     oscillator
      DFDU(3,1) = 0.D0
      DFDU(3,2) = 0.D0
      DFDU(3,3) = 1.D0 - SS - 2.D0*X*X
      DFDU(3,4) = OMEGA - 2.D0*X*Y
      DFDU(4,1) = 0.D0
      DFDU(4,2) = 0.D0
      DFDU(4,3) = -OMEGA - 2.D0*X*Y
      DFDU(4,4) = 1.D0 - SS - 2.D0*Y*Y

      IF(IJAC.EQ.1)RETURN

!     omega
      DFDP(1,1) = 0.D0
      DFDP(2,1) = 0.D0
      DFDP(3,1) = Y
      DFDP(4,1) = -X
!     A_1, A_2, k_1, k_2
      DFDP(1:2,2) = X*H1(4:5)
      DFDP(1:2,3) = X*H2(4:5)
      DFDP(1:2,4) = -PHI1*H1(4:5)
      DFDP(1:2,5) = -PHI2*H2(4:5)
!     drag ratio: dR/dc_n xi = sum (n (n.xi) + (w (w.xi))/12), link 2 included
      W1 = (/ 0.D0, 0.D0, 1.D0, -1.D0, 0.D0 /)
      W3 = (/ 0.D0, 0.D0, 1.D0, 0.D0, 1.D0 /)
      E = DOT_PRODUCT(W1,XI)/12.D0
      G = DOT_PRODUCT(W3,XI)/12.D0
      V = N1*DOT_PRODUCT(N1,XI) + N3*DOT_PRODUCT(N3,XI) + W1*E + W3*G
      V(2) = V(2) + XI(2)
      V(3) = V(3) + XI(3)/12.D0
      CALL SOLVE(R,V)
      DFDP(1:2,6) = -V(4:5)
      DFDP(3:4,2:6) = 0.D0

      END SUBROUTINE FUNC

      SUBROUTINE STPNT(NDIM,U,PAR,T)
!     ---------- -----
!     The homotopy's start: without forcing (A_1 = 0) the straight swimmer
!     phi = 0 with the oscillator on its cycle is the periodic solution.
      IMPLICIT NONE
      INTEGER, INTENT(IN) :: NDIM
      DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM),PAR(*)
      DOUBLE PRECISION, INTENT(IN) :: T
      DOUBLE PRECISION TPI

      TPI = 8*ATAN(1.0D0)
      PAR(1) = 2.D0
      PAR(2) = 0.D0
      PAR(3) = 0.D0
      PAR(4) = 0.01D0
      PAR(5) = 1.D0
      PAR(6) = 2.D0
      PAR(11) = TPI/PAR(1)

      U(1) = 0.D0
      U(2) = 0.D0
      U(3) = SIN(TPI*T)
      U(4) = COS(TPI*T)

      END SUBROUTINE STPNT

      SUBROUTINE BCND
      END SUBROUTINE BCND

      SUBROUTINE ICND
      END SUBROUTINE ICND

      SUBROUTINE FOPT
      END SUBROUTINE FOPT

      SUBROUTINE PVLS
      END SUBROUTINE PVLS
